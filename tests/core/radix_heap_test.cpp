#include "nrg/core/radix_heap.h"

#include <gtest/gtest.h>

#include <optional>
#include <queue>
#include <random>
#include <vector>

namespace {

// A Dijkstra-like sweep: every key pushed is the popped key plus a non-negative step. The keys
// must come out in the same order as from std::priority_queue.
TEST(RadixHeap, MonotoneSweepMatchesABinaryHeap) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.0, 2.0);
  std::uniform_int_distribution<int> fan(0, 3);
  nrg::RadixHeap<int> radix;
  std::priority_queue<double, std::vector<double>, std::greater<>> binary;
  for (int i = 0; i < 5; ++i) {
    const double k = step(rng);
    radix.push(k, i);
    binary.push(k);
  }
  radix.push(0.0, -1);  // zero and duplicate keys are allowed
  binary.push(0.0);
  radix.push(0.0, -2);
  binary.push(0.0);
  int popped = 0;
  while (!binary.empty()) {
    ASSERT_FALSE(radix.empty());
    ASSERT_EQ(radix.size(), binary.size());
    const auto [key, value] = radix.pop();
    ASSERT_EQ(key, binary.top()) << "at pop " << popped;
    binary.pop();
    if (++popped < 20000) {
      for (int c = fan(rng); c > 0; --c) {
        const double k = key + (c == 1 ? 0.0 : step(rng));
        radix.push(k, value + 1);
        binary.push(k);
      }
    }
  }
  EXPECT_TRUE(radix.empty());
  EXPECT_GT(popped, 1000);
}

// Large buckets are split further and short ones become runs: a burst of thousands of keys,
// then a sweep whose steps are now and then tiny (keys close to the front), with bursts of a
// hundred. Every value is distinct, so peek() is checked against the very item popped.
TEST(RadixHeap, BurstsAndRunsComeOutInOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> wide(0.0, 100.0), tiny(0.0, 1e-3), step(0.0, 5.0);
  std::uniform_int_distribution<int> kind(0, 9);
  nrg::RadixHeap<int> radix;
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> binary;
  int pushed = 0;
  for (; pushed < 5000; ++pushed) {
    const double k = wide(rng);
    radix.push(k, pushed);
    binary.emplace(k, pushed);
  }
  int popped = 0, peeked = 0;
  while (!binary.empty()) {
    ASSERT_EQ(radix.size(), binary.size());
    const int* next = radix.peek();
    const std::optional<int> promised = next ? std::optional<int>(*next) : std::nullopt;
    const auto [key, value] = radix.pop();
    ASSERT_EQ(key, binary.top().first) << "at pop " << popped;
    binary.pop();
    if (promised) {
      ASSERT_EQ(value, *promised) << "peek at pop " << popped;
      ++peeked;
    }
    if (++popped < 30000) {
      const int k = kind(rng);
      const int n = k == 0 ? 100 : k < 6 ? 1 : 2;
      for (int c = 0; c < n; ++c, ++pushed) {
        const double later = key + (k < 3 ? tiny(rng) : step(rng));
        radix.push(later, pushed);
        binary.emplace(later, pushed);
      }
    }
  }
  EXPECT_TRUE(radix.empty());
  EXPECT_GT(popped, 30000);
  EXPECT_GT(peeked, popped / 2);  // mostly known without a refill
}

// Two keys far apart share a bucket, so they become a run whose range then fills with a front of
// thousands of keys: the run grows past its limit and goes back into the buckets, in order.
TEST(RadixHeap, AGrowingRunGoesBackIntoTheBuckets) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> step(0.0, 1e-4);
  nrg::RadixHeap<int> radix;
  std::priority_queue<double, std::vector<double>, std::greater<>> binary;
  for (const double k : {1.0, 1.9}) {
    radix.push(k, 0);
    binary.push(k);
  }
  int popped = 0;
  while (!binary.empty()) {
    ASSERT_EQ(radix.size(), binary.size());
    const double key = radix.pop().first;
    ASSERT_EQ(key, binary.top()) << "at pop " << popped;
    binary.pop();
    if (++popped < 20000) {
      for (int c = popped < 2000 ? 2 : 1; c > 0; --c) {  // the front grows to 2,000 keys, then moves
        const double later = key + step(rng);
        radix.push(later, popped);
        binary.push(later);
      }
    }
  }
  EXPECT_TRUE(radix.empty());
}

// The run is popped from its smallest key up: a later key below the last popped one is raised
// to that key (not to the run's smallest), a key equal to the run's largest still comes after
// everything below it, and clear() forgets a run that was not used up.
TEST(RadixHeap, RunClampsToTheLastPoppedAndClearForgetsIt) {
  nrg::RadixHeap<int> q;
  q.push(2.0, 1);
  q.push(3.0, 2);
  q.push(5.0, 3);
  EXPECT_EQ(q.pop(), (std::pair<double, int>{2.0, 1}));
  EXPECT_EQ(q.pop(), (std::pair<double, int>{3.0, 2}));
  q.push(1.0, 4);  // raised to 3
  EXPECT_EQ(q.pop(), (std::pair<double, int>{3.0, 4}));
  q.push(5.0, 5);  // equal to the run's largest
  q.push(4.0, 6);  // inside the run
  EXPECT_EQ(q.pop(), (std::pair<double, int>{4.0, 6}));
  const auto a = q.pop(), b = q.pop();
  EXPECT_EQ(a.first, 5.0);
  EXPECT_EQ(b.first, 5.0);
  EXPECT_EQ(a.second + b.second, 8);
  q.push(6.0, 7);
  q.push(7.0, 8);
  EXPECT_EQ(q.pop(), (std::pair<double, int>{6.0, 7}));
  ASSERT_NE(q.peek(), nullptr);
  EXPECT_EQ(*q.peek(), 8);
  q.clear();
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.peek(), nullptr);
  q.push(0.5, 9);
  EXPECT_EQ(q.pop(), (std::pair<double, int>{0.5, 9}));
  EXPECT_TRUE(q.empty());
}

TEST(RadixHeap, KeysBelowTheLastPoppedAreRaisedToIt) {
  nrg::RadixHeap<int> q;
  q.push(2.0, 1);
  q.push(5.0, 2);
  EXPECT_EQ(q.pop().first, 2.0);
  q.push(1.0, 3);  // below 2: rounding in a sweep
  q.push(-1.0, 4);
  const auto a = q.pop(), b = q.pop();
  EXPECT_EQ(a.first, 2.0);
  EXPECT_EQ(b.first, 2.0);
  EXPECT_EQ(a.second + b.second, 7);
  EXPECT_EQ(q.pop(), (std::pair<double, int>{5.0, 2}));
  EXPECT_TRUE(q.empty());
  q.push(3.0, 5);
  q.clear();  // forgets the last key too
  EXPECT_TRUE(q.empty());
  q.push(0.5, 6);
  EXPECT_EQ(q.pop(), (std::pair<double, int>{0.5, 6}));
}

}  // namespace
