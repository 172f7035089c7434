#include "nrg/core/radix_heap.h"

#include <gtest/gtest.h>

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
