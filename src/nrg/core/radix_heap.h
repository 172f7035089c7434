#pragma once
// A monotone priority queue: R. K. Ahuja, K. Mehlhorn, J. B. Orlin and R. E. Tarjan, "Faster
// algorithms for the shortest path problem", J. ACM 37(2), 1990 (the radix heap), over the bit
// patterns of non-negative doubles, which order like the doubles.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace nrg {

/// Min-queue of (key, value) for Dijkstra-like sweeps whose keys never fall below the last key
/// popped. Keys are non-negative doubles; a key below the last popped one (rounding) is queued at
/// that key. Equal keys come out in no particular but deterministic order. Amortized O(log
/// range) per item, with the items of one bucket in one contiguous vector.
template <class Value>
class RadixHeap {
 public:
  /// Queues value at key (>= 0; NaN and negative keys are queued at 0 or the last popped key).
  void push(double key, Value value) {
    std::uint64_t k = key > 0 ? std::bit_cast<std::uint64_t>(key) : 0;
    if (k < last_) k = last_;
    buckets_[bucketOf(k)].push_back({k, value});
    ++size_;
  }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  /// Removes and returns an item of the smallest key (as queued). The queue must not be empty.
  std::pair<double, Value> pop() {
    if (buckets_[0].empty()) refill();
    const Entry e = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return {std::bit_cast<double>(e.key), e.value};
  }
  /// Empties the queue and forgets the last key (keeps the memory).
  void clear() {
    for (auto& b : buckets_) b.clear();
    size_ = 0;
    last_ = 0;
  }

 private:
  struct Entry {
    std::uint64_t key;
    Value value;
  };
  [[nodiscard]] int bucketOf(std::uint64_t k) const { return k == last_ ? 0 : 64 - std::countl_zero(k ^ last_); }
  void refill() {
    int i = 1;
    while (buckets_[static_cast<std::size_t>(i)].empty()) ++i;
    auto& from = buckets_[static_cast<std::size_t>(i)];
    std::uint64_t m = from.front().key;
    for (const Entry& e : from) m = e.key < m ? e.key : m;
    last_ = m;
    for (const Entry& e : from) buckets_[static_cast<std::size_t>(bucketOf(e.key))].push_back(e);
    from.clear();
  }

  std::array<std::vector<Entry>, 65> buckets_;
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

}  // namespace nrg
