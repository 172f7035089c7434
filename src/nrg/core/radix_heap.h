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
/// range) per item, with the items of one bucket in one contiguous vector; a bucket of at most
/// 64 items, when it comes up, is sorted into a run instead of being split further, and later
/// keys below the run's largest are inserted into it (moving at most 256 items: a run that long
/// goes back into the buckets). On the exact geodesics' window queue of a 20k torus grid each
/// item had moved 7.5 times, and the propagation became 5% faster.
template <class Value>
class RadixHeap {
 public:
  /// Queues value at key (>= 0; NaN and negative keys are queued at 0 or the last popped key).
  void push(double key, Value value) {
    std::uint64_t k = key > 0 ? std::bit_cast<std::uint64_t>(key) : 0;
    if (k < popped_) k = popped_;
    ++size_;
    if (!run_.empty() && k < run_.front().key) {
      if (run_.size() >= kRunLimit) {
        // A run that keeps growing (a wide first bucket, then a front of many close keys) goes
        // back into the buckets: each of its keys is >= popped_ >= last_, so it has its bucket.
        for (const Entry& e : run_) buckets_[bucketOf(e.key)].push_back(e);
        run_.clear();
        buckets_[bucketOf(k)].push_back({k, value});
        return;
      }
      // Inside the sorted run's range: insert in place (the run is short).
      run_.push_back({k, value});
      std::size_t i = run_.size() - 1;
      while (i > 0 && run_[i - 1].key < k) {
        run_[i] = run_[i - 1];
        --i;
      }
      run_[i] = {k, value};
      return;
    }
    buckets_[bucketOf(k)].push_back({k, value});
  }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  /// Removes and returns an item of the smallest key (as queued). The queue must not be empty.
  std::pair<double, Value> pop() {
    if (buckets_[0].empty() && run_.empty()) refill();
    auto& from = buckets_[0].empty() ? run_ : buckets_[0];
    const Entry e = from.back();
    from.pop_back();
    --size_;
    popped_ = e.key;
    return {std::bit_cast<double>(e.key), e.value};
  }
  /// The value that pop() would return next, when that needs no refill; else nullptr. For
  /// prefetching what the next item points to.
  [[nodiscard]] const Value* peek() const {
    if (!buckets_[0].empty()) return &buckets_[0].back().value;
    return run_.empty() ? nullptr : &run_.back().value;
  }
  /// Empties the queue and forgets the last key (keeps the memory).
  void clear() {
    for (auto& b : buckets_) b.clear();
    run_.clear();
    size_ = 0;
    last_ = 0;
    popped_ = 0;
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
    if (from.size() <= kRunLength) {
      // A short bucket is sorted once (decreasing, popped from the back) instead of being
      // redistributed bucket by bucket as its items come up.
      run_.assign(from.begin(), from.end());
      for (std::size_t j = 1; j < run_.size(); ++j) {
        const Entry x = run_[j];
        std::size_t at = j;
        for (; at > 0 && run_[at - 1].key < x.key; --at) run_[at] = run_[at - 1];
        run_[at] = x;
      }
      last_ = run_.back().key;
    } else {
      std::uint64_t m = from.front().key;
      for (const Entry& e : from) m = e.key < m ? e.key : m;
      last_ = m;
      for (const Entry& e : from) buckets_[static_cast<std::size_t>(bucketOf(e.key))].push_back(e);
    }
    from.clear();
  }

  static constexpr std::size_t kRunLength = 64;             // buckets up to this size become a run
  static constexpr std::size_t kRunLimit = 4 * kRunLength;  // a run this long goes back into the buckets
  std::array<std::vector<Entry>, 65> buckets_;
  // The smallest items, sorted by decreasing key, every one no greater than any item in a bucket.
  std::vector<Entry> run_;
  std::uint64_t last_ = 0;    // the bucket origin: buckets hold keys by their highest bit that differs from it
  std::uint64_t popped_ = 0;  // the last key popped (>= last_)
  std::size_t size_ = 0;
};

}  // namespace nrg
