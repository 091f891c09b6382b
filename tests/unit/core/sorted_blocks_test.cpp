#include "imupos/core/sorted_blocks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <vector>

namespace imupos::core {
namespace {

// The brute force: the same values sorted.
std::vector<double> Sorted(const std::deque<double>& values) {
  std::vector<double> s(values.begin(), values.end());
  std::sort(s.begin(), s.end());
  return s;
}

// Every rank and a few counts of the structure against the sorted copy.
void ExpectSameOrder(const SortedBlocks& b, const std::deque<double>& values,
                     std::mt19937_64& rng) {
  const std::vector<double> s = Sorted(values);
  ASSERT_EQ(b.size(), s.size());
  for (std::size_t k = 0; k < s.size(); ++k) ASSERT_EQ(b.Kth(k), s[k]) << "rank " << k;
  for (int i = 0; i < 8 && !s.empty(); ++i) {
    const double v = s[rng() % s.size()] + (i % 2 == 0 ? 0.0 : 1e-9);
    const auto below =
        static_cast<std::size_t>(std::lower_bound(s.begin(), s.end(), v) - s.begin());
    ASSERT_EQ(b.CountBelow(v), below) << v;
  }
  // The exact sums, and those of ranges bounded by stored values, between them and outside.
  SortedBlocks::Wide sum = 0, sum_sq = 0;
  for (double v : s) {
    sum += SortedBlocks::Fixed(v);
    sum_sq += static_cast<SortedBlocks::Wide>(SortedBlocks::Fixed(v)) * SortedBlocks::Fixed(v);
  }
  ASSERT_TRUE(b.Sum() == sum);
  ASSERT_TRUE(b.SumOfSquares() == sum_sq);
  for (int i = 0; i < 8 && !s.empty(); ++i) {
    double lo = s[rng() % s.size()] - (i % 3 == 0 ? 1e-9 : 0.0);
    double hi = s[rng() % s.size()] + (i % 3 == 1 ? 1e-9 : 0.0);
    if (i == 7) hi = lo - 1.0;  // an empty range
    std::size_t count = 0;
    SortedBlocks::Wide within = 0;
    for (double v : s) {
      if (v >= lo && v <= hi) {
        ++count;
        within += SortedBlocks::Fixed(v);
      }
    }
    const SortedBlocks::RangeSum r = b.Within(lo, hi);
    ASSERT_EQ(r.count, count) << lo << " " << hi;
    ASSERT_TRUE(r.sum == within) << lo << " " << hi;
  }
}

TEST(SortedBlocks, EmptyHoldsNothingAndErasesNothing) {
  SortedBlocks b(16);
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.size(), 0u);
  EXPECT_FALSE(b.Erase(1.0));
  EXPECT_EQ(b.CountBelow(1.0), 0u);
}

TEST(SortedBlocks, OneValueIsEveryRankAndLeavesWhenErased) {
  SortedBlocks b(1);
  ASSERT_TRUE(b.Insert(2.5));
  EXPECT_EQ(b.Kth(0), 2.5);
  EXPECT_EQ(b.CountBelow(2.5), 0u);
  EXPECT_EQ(b.CountBelow(3.0), 1u);
  EXPECT_FALSE(b.Insert(1.0));  // full
  EXPECT_FALSE(b.Erase(1.0));   // not stored
  EXPECT_TRUE(b.Erase(2.5));
  EXPECT_TRUE(b.empty());
}

TEST(SortedBlocks, NaNIsNeverStored) {
  SortedBlocks b(8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(b.Insert(nan));
  EXPECT_EQ(b.size(), 0u);
  ASSERT_TRUE(b.Insert(1.0));
  EXPECT_FALSE(b.Insert(nan));
  EXPECT_FALSE(b.Erase(nan));
  EXPECT_EQ(b.size(), 1u);
  EXPECT_EQ(b.Kth(0), 1.0);
}

TEST(SortedBlocks, EqualValuesAreKeptOncePerInsertion) {
  SortedBlocks b(300);
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(b.Insert(i % 3 == 0 ? 1.0 : 2.0));
  EXPECT_EQ(b.CountBelow(2.0), 100u);
  EXPECT_EQ(b.Kth(99), 1.0);
  EXPECT_EQ(b.Kth(100), 2.0);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(b.Erase(1.0));
  EXPECT_FALSE(b.Erase(1.0));
  EXPECT_EQ(b.size(), 200u);
  EXPECT_EQ(b.Kth(0), 2.0);
}

// A sliding window, as the rest window uses it: the oldest leaves, the newest enters.
TEST(SortedBlocks, SlidingWindowMatchesASortedCopyAtEveryWindowSize) {
  std::mt19937_64 rng(7);
  for (const std::size_t capacity : {1u, 2u, 3u, 31u, 64u, 65u, 200u, 1000u}) {
    SortedBlocks b(capacity);
    std::deque<double> window;
    std::normal_distribution<double> noise(9.8, 0.01);
    for (int i = 0; i < 3000; ++i) {
      if (window.size() == capacity) {
        ASSERT_TRUE(b.Erase(window.front()));
        window.pop_front();
      }
      const double v = noise(rng);
      ASSERT_TRUE(b.Insert(v));
      window.push_back(v);
      if (i % 97 == 0 || i < 70) ExpectSameOrder(b, window, rng);
    }
    ExpectSameOrder(b, window, rng);
  }
}

// Random insertions and removals, the size going up and down through the whole capacity, with
// quantised values (many equal) and spikes: every split, merge and pool-exhaustion path.
TEST(SortedBlocks, RandomInsertionsAndRemovalsMatchASortedCopy) {
  std::mt19937_64 rng(11);
  for (const std::size_t capacity : {64u, 129u, 512u, 4096u}) {
    SortedBlocks b(capacity);
    std::deque<double> values;
    std::uniform_int_distribution<int> level(-40, 40);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double fill_bias = 0.8;  // the share of insertions; flips to drain and refill
    for (int i = 0; i < 40000; ++i) {
      if (i % 5000 == 0) fill_bias = 1.0 - fill_bias;
      const bool insert = values.empty() || (values.size() < capacity && unit(rng) < fill_bias);
      if (insert) {
        const double v = unit(rng) < 0.02 ? 1e3 * (unit(rng) - 0.5) : 0.25 * level(rng);
        ASSERT_TRUE(b.Insert(v));
        values.push_back(v);
      } else {
        const std::size_t at = rng() % values.size();
        ASSERT_TRUE(b.Erase(values[at]));
        values.erase(values.begin() + static_cast<std::ptrdiff_t>(at));
      }
      if (i % 1009 == 0) ExpectSameOrder(b, values, rng);
    }
    ExpectSameOrder(b, values, rng);
    b.Clear();
    EXPECT_TRUE(b.empty());
    ASSERT_TRUE(b.Insert(3.0));
    EXPECT_EQ(b.Kth(0), 3.0);
  }
}

// Clear hands every pool block out afresh: a structure cleared while full, with blocks given
// back and taken again, fills to its capacity once more (the pool's merges included) and orders
// and sums exactly as a new one.
TEST(SortedBlocks, AClearedStructureFillsToCapacityAgainAndMatchesASortedCopy) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> level(-300, 300);
  for (const std::size_t capacity : {64u, 1000u, 4096u}) {
    SortedBlocks b(capacity);
    for (int round = 0; round < 4; ++round) {
      std::deque<double> values;
      // Up to full, then churn at full (splits that find the pool exhausted merge first).
      while (values.size() < capacity) {
        const double v = 0.5 * level(rng);
        ASSERT_TRUE(b.Insert(v));
        values.push_back(v);
      }
      for (int i = 0; i < 3000; ++i) {
        const std::size_t at = rng() % values.size();
        ASSERT_TRUE(b.Erase(values[at]));
        values.erase(values.begin() + static_cast<std::ptrdiff_t>(at));
        const double v = round % 2 == 0 ? 0.5 * level(rng) : 1e-3 * i;  // random, or ascending
        ASSERT_TRUE(b.Insert(v));
        values.push_back(v);
      }
      EXPECT_FALSE(b.Insert(1.0)) << "full at " << capacity;
      ExpectSameOrder(b, values, rng);
      b.Clear();
      EXPECT_TRUE(b.empty());
      EXPECT_TRUE(b.Sum() == 0);
      EXPECT_TRUE(b.Within(-1e9, 1e9).count == 0);
    }
  }
}

// Ascending and descending runs put every value into the first or the last block.
TEST(SortedBlocks, SortedRunsFillAndDrainFromEitherEnd) {
  std::mt19937_64 rng(3);
  SortedBlocks b(1000);
  std::deque<double> values;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(b.Insert(i));
    values.push_back(i);
  }
  ExpectSameOrder(b, values, rng);
  for (int i = 0; i < 1000; i += 2) ASSERT_TRUE(b.Erase(i));  // every other: blocks thin out
  for (int i = 0; i < 1000; i += 2) {
    values.erase(std::find(values.begin(), values.end(), static_cast<double>(i)));
  }
  ExpectSameOrder(b, values, rng);
  for (int i = 0; i < 500; ++i) {
    ASSERT_TRUE(b.Insert(-i));
    values.push_back(-i);
  }
  ExpectSameOrder(b, values, rng);
}

TEST(SortedBlocks, FixedPointRoundsToTheNearestStepAndClampsAtTheLimit) {
  constexpr double kStep = 1.0 / (1 << SortedBlocks::kFixedBits);
  EXPECT_EQ(SortedBlocks::Fixed(0.0), 0);
  EXPECT_EQ(SortedBlocks::Fixed(1.0), std::int64_t{1} << SortedBlocks::kFixedBits);
  EXPECT_EQ(SortedBlocks::Fixed(-1.0), -(std::int64_t{1} << SortedBlocks::kFixedBits));
  EXPECT_EQ(SortedBlocks::Fixed(0.4 * kStep), 0);
  EXPECT_EQ(SortedBlocks::Fixed(0.6 * kStep), 1);
  EXPECT_EQ(SortedBlocks::Fixed(-0.6 * kStep), -1);
  EXPECT_EQ(SortedBlocks::Fixed(1e9), SortedBlocks::Fixed(SortedBlocks::kFixedLimit));
  EXPECT_EQ(SortedBlocks::Fixed(-1e9), -SortedBlocks::Fixed(SortedBlocks::kFixedLimit));
  EXPECT_NEAR(SortedBlocks::FromFixed(SortedBlocks::Fixed(9.80665)), 9.80665, 0.5 * kStep);
}

// Two short sorted sequences of integer levels in [0, top] (ties within and across them), and
// their merge sorted: the brute force for the two-sequence selections.
struct TwoSorted {
  std::vector<double> a, c, merged;
};
TwoSorted RandomTwoSorted(std::mt19937_64& rng, int top) {
  std::uniform_int_distribution<int> value(0, top);
  TwoSorted t;
  t.a.resize(rng() % 12);
  t.c.resize(rng() % 12);
  for (double& x : t.a) x = value(rng);
  for (double& x : t.c) x = value(rng);
  std::sort(t.a.begin(), t.a.end());
  std::sort(t.c.begin(), t.c.end());
  t.merged = t.a;
  t.merged.insert(t.merged.end(), t.c.begin(), t.c.end());
  std::sort(t.merged.begin(), t.merged.end());
  return t;
}

TEST(KthOfTwo, IsTheKthOfTheMergedSequences) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 400; ++trial) {
    const TwoSorted t = RandomTwoSorted(rng, 20);
    const std::vector<double>& merged = t.merged;
    const auto fa = [&t](std::size_t i) { return t.a[i]; };
    const auto fc = [&t](std::size_t i) { return t.c[i]; };
    for (std::size_t k = 0; k < merged.size(); ++k) {
      ASSERT_EQ(KthOfTwo(fa, t.a.size(), fc, t.c.size(), k), merged[k]) << trial << " " << k;
    }
  }
}

TEST(KthPairOfTwo, IsTheKthAndTheOneBeforeItOfTheMergedSequences) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 400; ++trial) {
    const TwoSorted t = RandomTwoSorted(rng, 8);  // few levels: many ties across a and c
    const std::vector<double>& merged = t.merged;
    const auto fa = [&t](std::size_t i) { return t.a[i]; };
    const auto fc = [&t](std::size_t i) { return t.c[i]; };
    for (std::size_t k = 1; k < merged.size(); ++k) {
      double kth = -1.0, before = -1.0;
      KthPairOfTwo(fa, t.a.size(), fc, t.c.size(), k, &kth, &before);
      ASSERT_EQ(kth, merged[k]) << trial << " " << k;
      ASSERT_EQ(before, merged[k - 1]) << trial << " " << k;
    }
  }
}

TEST(CountAtMost, CountsTheLeadingValuesNotAboveTheLimit) {
  const std::vector<double> v{1.0, 2.0, 2.0, 3.0};
  const auto f = [&v](std::size_t i) { return v[i]; };
  EXPECT_EQ(CountAtMost(f, 0, 5.0), 0u);
  EXPECT_EQ(CountAtMost(f, v.size(), 0.5), 0u);
  EXPECT_EQ(CountAtMost(f, v.size(), 2.0), 3u);
  EXPECT_EQ(CountAtMost(f, v.size(), 3.0), 4u);
}

}  // namespace
}  // namespace imupos::core
