#include "imupos/core/ring_buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace imupos::core {
namespace {

std::vector<int> Contents(const RingBuffer<int>& ring) {
  std::vector<int> out;
  for (std::size_t i = 0; i < ring.size(); ++i) out.push_back(ring[i]);
  return out;
}

TEST(RingBuffer, IndexesOldestFirstUntilFull) {
  RingBuffer<int> ring(4);
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.capacity(), 4u);
  for (int i = 1; i <= 3; ++i) ring.PushBack(i);
  EXPECT_EQ(Contents(ring), (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(ring.full());
  EXPECT_EQ(ring.front(), 1);
  EXPECT_EQ(ring.back(), 3);
}

TEST(RingBuffer, APushWhenFullOverwritesTheOldest) {
  RingBuffer<int> ring(3);
  for (int i = 1; i <= 7; ++i) ring.PushBack(i);
  EXPECT_TRUE(ring.full());
  EXPECT_EQ(ring.size(), 3u);
  EXPECT_EQ(Contents(ring), (std::vector<int>{5, 6, 7}));
}

TEST(RingBuffer, PopFrontDropsTheOldestAndMakesRoom) {
  RingBuffer<int> ring(3);
  for (int i = 1; i <= 4; ++i) ring.PushBack(i);  // 2 3 4, the first slot reused
  ring.PopFront();
  EXPECT_EQ(Contents(ring), (std::vector<int>{3, 4}));
  ring.PushBack(5);
  ring.PushBack(6);  // overwrites 3
  EXPECT_EQ(Contents(ring), (std::vector<int>{4, 5, 6}));
  while (!ring.empty()) ring.PopFront();
  ring.PushBack(7);
  EXPECT_EQ(Contents(ring), (std::vector<int>{7}));
}

TEST(RingBuffer, ClearEmptiesButKeepsTheCapacity) {
  RingBuffer<int> ring(2);
  ring.PushBack(1);
  ring.PushBack(2);
  ring.Clear();
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.capacity(), 2u);
  ring.PushBack(3);
  EXPECT_EQ(Contents(ring), (std::vector<int>{3}));
}

TEST(RingBuffer, ElementsCanBeChangedInPlace) {
  RingBuffer<int> ring(3);
  for (int i = 1; i <= 5; ++i) ring.PushBack(i);  // 3 4 5, wrapped
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] *= 10;
  ring.back() += 1;
  EXPECT_EQ(Contents(ring), (std::vector<int>{30, 40, 51}));
}

TEST(RingBuffer, ACapacityOfZeroHoldsTheNewestValue) {
  RingBuffer<int> ring(0);
  EXPECT_EQ(ring.capacity(), 1u);
  ring.PushBack(1);
  ring.PushBack(2);
  EXPECT_EQ(Contents(ring), (std::vector<int>{2}));
}

TEST(RingBuffer, StorageDoesNotMoveWhilePushing) {
  // No allocation after construction: the slots stay where the constructor put them.
  RingBuffer<int> ring(8);
  ring.PushBack(0);
  const int* first_slot = &ring[0];
  for (int i = 1; i < 100; ++i) ring.PushBack(i);
  const int* lowest = &ring[0];
  for (std::size_t i = 0; i < ring.size(); ++i) lowest = std::min<const int*>(lowest, &ring[i]);
  EXPECT_EQ(lowest, first_slot);
  EXPECT_EQ(Contents(ring), (std::vector<int>{92, 93, 94, 95, 96, 97, 98, 99}));
}

}  // namespace
}  // namespace imupos::core
