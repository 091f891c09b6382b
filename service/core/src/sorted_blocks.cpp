#include "imupos/core/sorted_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace imupos::core {
namespace {

// The first index in [0, n) whose value is >= v (less(x) false), or n: a binary search whose
// steps are conditional moves, not branches (random values would mispredict half of them).
template <class T, class Less>
std::size_t FirstNotLess(const T* x, std::size_t n, const Less& less) noexcept {
  if (n == 0) return 0;
  const T* base = x;
  std::size_t len = n;
  while (len > 1) {
    const std::size_t half = len / 2;
    // A mask, not a ?: the compiler would branch on.
    base += half & (std::size_t{0} - static_cast<std::size_t>(less(base[half - 1])));
    len -= half;
  }
  return static_cast<std::size_t>(base - x) + (less(*base) ? 1 : 0);
}

std::size_t LowerBound(const double* x, std::size_t n, double v) noexcept {
  return FirstNotLess(x, n, [v](double e) { return e < v; });
}

std::size_t UpperBound(const double* x, std::size_t n, double v) noexcept {
  return FirstNotLess(x, n, [v](double e) { return e <= v; });
}

}  // namespace

// A block never stays full (it is split in two halves). The pool holds 2 N / kBlock + 2 blocks:
// when a split finds it empty, two neighbours fit one block and are merged first.
SortedBlocks::SortedBlocks(std::size_t capacity)
    : capacity_(std::max<std::size_t>(capacity, 1)),
      values_((2 * capacity_ / kBlock + 2) * kBlock),
      count_(2 * capacity_ / kBlock + 2, 0),
      free_(),
      order_(count_.size(), 0),
      max_(count_.size(), 0.0),
      block_sum_(count_.size(), 0),
      prefix_(count_.size(), 0) {
  free_.reserve(count_.size());
}

std::size_t SortedBlocks::MemoryBytes(std::size_t capacity) {
  const std::size_t blocks = 2 * std::max<std::size_t>(capacity, 1) / kBlock + 2;
  return blocks * (kBlock * sizeof(double) + 4 * sizeof(std::uint32_t) + sizeof(double) +
                   sizeof(std::int64_t));
}

void SortedBlocks::Clear() noexcept {
  // O(1): every pool block is fresh again (Acquire sets what a block starts with), so a rest's
  // end, which clears six windows of up to N values, costs nothing that grows with N.
  free_.clear();
  fresh_ = 0;
  blocks_ = 0;
  size_ = 0;
  sum_ = 0;
  sum_sq_ = 0;
  indexed_ = false;
}

bool SortedBlocks::PoolExhausted() const noexcept {
  return free_.empty() && fresh_ == count_.size();
}

std::uint32_t SortedBlocks::Acquire() noexcept {
  std::uint32_t b;
  if (free_.empty()) {
    b = fresh_++;
  } else {
    b = free_.back();
    free_.pop_back();
  }
  block_sum_[b] = 0;
  return b;
}

void SortedBlocks::Add(std::uint32_t block, double v) noexcept {
  const std::int64_t q = Fixed(v);
  block_sum_[block] += q;
  sum_ += q;
  sum_sq_ += static_cast<Wide>(q) * q;
}

void SortedBlocks::Take(std::uint32_t block, double v) noexcept {
  const std::int64_t q = Fixed(v);
  block_sum_[block] -= q;
  sum_ -= q;
  sum_sq_ -= static_cast<Wide>(q) * q;
}

std::size_t SortedBlocks::FindBlock(double v) const noexcept {
  return LowerBound(max_.data(), blocks_, v);
}

bool SortedBlocks::Insert(double v) noexcept {
  if (std::isnan(v) || size_ >= capacity_) return false;
  if (blocks_ == 0) {
    order_[0] = Acquire();
    count_[0] = 0;
    blocks_ = 1;
    max_[0] = v;
  }
  std::size_t position = FindBlock(v);
  if (position == blocks_) position = blocks_ - 1;  // above every value: the last block
  const std::uint32_t b = order_[position];
  double* data = Data(b);
  const std::uint32_t n = count_[position];
  // After equal values (upper bound): the block's order is that of arrival among equals.
  double* at = data + UpperBound(data, n, v);
  std::memmove(at + 1, at, static_cast<std::size_t>(data + n - at) * sizeof(double));
  *at = v;
  Add(b, v);
  count_[position] = n + 1;
  max_[position] = data[n];
  ++size_;
  indexed_ = false;
  if (n + 1 == kBlock) Split(position);
  return true;
}

void SortedBlocks::Split(std::size_t position) noexcept {
  if (PoolExhausted()) {
    // Merges are lazy (Erase): with every pool block in use, more than 2 N / kBlock + 1 blocks
    // hold N values, so two neighbours fit one block (else each pair would hold kBlock).
    for (std::size_t p = 0; p + 1 < blocks_; ++p) {
      if (count_[p] + count_[p + 1] < kBlock) {
        Merge(p);
        if (p < position) --position;
        break;
      }
    }
  }
  // A full block gives its upper half to a new block after it.
  const std::uint32_t b = order_[position];
  const std::uint32_t nb = Acquire();
  const std::uint32_t keep = static_cast<std::uint32_t>(kBlock / 2);
  const std::uint32_t move = count_[position] - keep;
  std::memcpy(Data(nb), Data(b) + keep, move * sizeof(double));
  std::int64_t moved = 0;
  for (std::uint32_t i = 0; i < move; ++i) moved += Fixed(Data(nb)[i]);
  block_sum_[b] -= moved;
  block_sum_[nb] = moved;
  const std::size_t after = blocks_ - position - 1;
  std::memmove(&order_[position + 2], &order_[position + 1], after * sizeof(std::uint32_t));
  std::memmove(&count_[position + 2], &count_[position + 1], after * sizeof(std::uint32_t));
  std::memmove(&max_[position + 2], &max_[position + 1], after * sizeof(double));
  order_[position + 1] = nb;
  count_[position] = keep;
  count_[position + 1] = move;
  max_[position + 1] = max_[position];
  max_[position] = Data(b)[keep - 1];
  ++blocks_;
}

void SortedBlocks::Merge(std::size_t position) noexcept {
  const std::uint32_t a = order_[position], b = order_[position + 1];
  std::memcpy(Data(a) + count_[position], Data(b), count_[position + 1] * sizeof(double));
  count_[position] += count_[position + 1];
  block_sum_[a] += block_sum_[b];
  max_[position] = max_[position + 1];
  block_sum_[b] = 0;
  RemovePosition(position + 1);
}

void SortedBlocks::RemovePosition(std::size_t position) noexcept {
  free_.push_back(order_[position]);
  const std::size_t after = blocks_ - position - 1;
  std::memmove(&order_[position], &order_[position + 1], after * sizeof(std::uint32_t));
  std::memmove(&count_[position], &count_[position + 1], after * sizeof(std::uint32_t));
  std::memmove(&max_[position], &max_[position + 1], after * sizeof(double));
  --blocks_;
}

bool SortedBlocks::Erase(double v) noexcept {
  if (std::isnan(v)) return false;
  std::size_t position = FindBlock(v);
  if (position == blocks_) return false;
  const std::uint32_t b = order_[position];
  double* data = Data(b);
  const std::uint32_t n = count_[position];
  double* at = data + LowerBound(data, n, v);
  if (at == data + n || *at != v) return false;
  Take(b, v);
  std::memmove(at, at + 1, static_cast<std::size_t>(data + n - at - 1) * sizeof(double));
  count_[position] = n - 1;
  --size_;
  indexed_ = false;
  if (n == 1) {
    RemovePosition(position);
    return true;
  }
  max_[position] = data[n - 2];
  // A block and a neighbour that fit half a block are merged: merging as soon as they fit a
  // whole one would split and merge again at every other change (halves of kBlock / 2).
  if (position + 1 < blocks_ && count_[position] + count_[position + 1] <= kBlock / 2) {
    Merge(position);
  } else if (position > 0 && count_[position - 1] + count_[position] <= kBlock / 2) {
    Merge(position - 1);
  }
  return true;
}

void SortedBlocks::Index() const noexcept {
  std::uint32_t total = 0;
  for (std::size_t p = 0; p < blocks_; ++p) {
    total += count_[p];
    prefix_[p] = total;
  }
  indexed_ = true;
}

void SortedBlocks::Locate(std::size_t k, std::size_t* position,
                          std::size_t* offset) const noexcept {
  if (!indexed_) Index();
  // The first position whose running count exceeds k (an order statistic's probes jump about
  // the index: branches would mispredict).
  const auto rank = static_cast<std::uint32_t>(k);
  const std::size_t p =
      FirstNotLess(prefix_.data(), blocks_, [rank](std::uint32_t c) { return c <= rank; });
  *position = p;
  *offset = k - (p > 0 ? prefix_[p - 1] : 0);
}

double SortedBlocks::Kth(std::size_t k) const noexcept {
  std::size_t position, offset;
  Locate(k, &position, &offset);
  return Data(order_[position])[offset];
}

std::size_t SortedBlocks::CountBelow(double v) const noexcept {
  if (!indexed_) Index();
  const std::size_t position = FindBlock(v);
  if (position == blocks_) return size_;
  const double* data = Data(order_[position]);
  const std::size_t within = LowerBound(data, count_[position], v);
  return (position > 0 ? prefix_[position - 1] : 0) + within;
}

SortedBlocks::RangeSum SortedBlocks::Below(double lo) const noexcept {
  // From the smallest up: a clip's tail is a few blocks at most.
  RangeSum r;
  std::size_t p = 0;
  for (; p < blocks_ && max_[p] < lo; ++p) {
    r.count += count_[p];
    r.sum += block_sum_[order_[p]];
  }
  if (p == blocks_) return r;
  const double* data = Data(order_[p]);
  const std::size_t within = LowerBound(data, count_[p], lo);
  for (std::size_t i = 0; i < within; ++i) r.sum += Fixed(data[i]);
  r.count += within;
  return r;
}

SortedBlocks::RangeSum SortedBlocks::Above(double hi) const noexcept {
  // From the largest down, as Below.
  RangeSum r;
  std::size_t p = blocks_;
  for (; p > 0 && Data(order_[p - 1])[0] > hi; --p) {
    r.count += count_[p - 1];
    r.sum += block_sum_[order_[p - 1]];
  }
  if (p == 0) return r;
  const std::uint32_t b = order_[p - 1];
  const double* data = Data(b);
  for (std::size_t i = UpperBound(data, count_[p - 1], hi); i < count_[p - 1]; ++i) {
    r.sum += Fixed(data[i]);
    ++r.count;
  }
  return r;
}

SortedBlocks::RangeSum SortedBlocks::Within(double lo, double hi) const noexcept {
  RangeSum r;
  if (!(lo <= hi) || size_ == 0) return r;
  // All less the two tails: a clip keeps nearly every value, so the tails are short.
  const RangeSum below = Below(lo), above = Above(hi);
  r.count = size_ - below.count - above.count;
  r.sum = sum_ - below.sum - above.sum;
  return r;
}

}  // namespace imupos::core
