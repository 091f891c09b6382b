// SortedBlocks: a multiset of doubles kept in ascending order, for order statistics over a
// sliding window without sorting it again: insertion and removal cost O(log N + kBlock) and the
// k-th smallest O(log N) after an O(N / kBlock) index, where nth_element over the window costs
// O(N) every time it is asked. The values live in blocks of at most kBlock sorted values, taken
// from a pool sized once at construction: inserting, erasing and querying never allocate.
//
// NaN is never stored (Insert refuses it): it has no place in an order.
//
// The sums of the stored values (all of them, their squares, and those in a range of values) are
// kept exact, in fixed point (Fixed: 2^-kFixedBits steps): an integer sum is the same whatever
// the order of insertions and removals, so a sliding window's sums never drift from those of a
// fresh window holding the same values, and a range's sum costs the blocks outside it (a clip's
// tails: a few) instead of a pass over the values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace imupos::core {

class SortedBlocks {
 public:
  __extension__ using Wide = __int128;  // holds N * (kFixedLimit * 2^kFixedBits)^2 for N < 2^20

  // The fixed point of the sums: 2^-28 (3.7e-9) steps, far below any sensor's resolution, and
  // values clamped to +-2^14 (above the sample gate's largest range), so that a window of up to
  // 2^20 values sums its squares, and n times that, in a Wide without overflow.
  static constexpr int kFixedBits = 28;
  static constexpr double kFixedLimit = 16384.0;
  static_assert(kFixedBits == 28, "FromFixed and FromFixedSquared scale by 2^-28 and 2^-56");
  static std::int64_t Fixed(double v) noexcept {
    const double c = v < -kFixedLimit ? -kFixedLimit : (v > kFixedLimit ? kFixedLimit : v);
    // Adding and taking away 1.5 * 2^52 rounds to the nearest integer (ties to even) in the
    // default rounding mode, without a call into libm.
    const double scaled = c * (1 << kFixedBits);
    return static_cast<std::int64_t>((scaled + 0x1.8p52) - 0x1.8p52);
  }
  // A fixed-point sum, and a sum of squares (or products), in the values' units.
  static double FromFixed(Wide q) noexcept { return static_cast<double>(q) * 0x1p-28; }
  static double FromFixedSquared(Wide q) noexcept { return static_cast<double>(q) * 0x1p-56; }
  struct RangeSum {
    std::size_t count = 0;
    Wide sum = 0;  // of Fixed(value)
  };

  // Values per block: small enough that an insertion's move is a few cache lines, large enough
  // that the block index stays short (N / 32 entries at most for N values).
  static constexpr std::size_t kBlock = 64;

  // Holds up to capacity values (at least 1).
  explicit SortedBlocks(std::size_t capacity);
  static std::size_t MemoryBytes(std::size_t capacity);

  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }

  // Adds v. False, and nothing stored, when v is NaN or the multiset is full.
  bool Insert(double v) noexcept;
  // Removes one value equal to v. False when none is stored.
  bool Erase(double v) noexcept;
  void Clear() noexcept;

  // The k-th smallest value, k = 0 the smallest; k < size() is the caller's to check.
  double Kth(std::size_t k) const noexcept;
  // How many stored values are below v.
  std::size_t CountBelow(double v) const noexcept;

  // The exact sums of Fixed(value) and of its square over the stored values.
  Wide Sum() const noexcept { return sum_; }
  Wide SumOfSquares() const noexcept { return sum_sq_; }
  // The stored values in [lo, hi]: their count and the sum of their Fixed values. Costs
  // O(kBlock) plus a step per block below lo or above hi (a clip's tails: few).
  RangeSum Within(double lo, double hi) const noexcept;

 private:
  double* Data(std::uint32_t block) noexcept { return &values_[block * kBlock]; }
  const double* Data(std::uint32_t block) const noexcept { return &values_[block * kBlock]; }
  // The first block position whose largest value is >= v (blocks_ when none).
  std::size_t FindBlock(double v) const noexcept;
  void Split(std::size_t position) noexcept;
  // A pool block for a new position, empty (a given-back one first, else a fresh one); the pool
  // is exhausted when neither is left.
  std::uint32_t Acquire() noexcept;
  bool PoolExhausted() const noexcept;
  // Merges the blocks at position and position + 1 (their sizes fit one block).
  void Merge(std::size_t position) noexcept;
  void RemovePosition(std::size_t position) noexcept;
  // Rebuilds prefix_ after a change (on the first query after it).
  void Index() const noexcept;
  // The block position and offset of rank k, after Index().
  void Locate(std::size_t k, std::size_t* position, std::size_t* offset) const noexcept;
  // The values below lo, and those above hi: count and sum, in O(blocks of them + kBlock).
  RangeSum Below(double lo) const noexcept;
  RangeSum Above(double hi) const noexcept;
  void Add(std::uint32_t block, double v) noexcept;
  void Take(std::uint32_t block, double v) noexcept;

  std::size_t capacity_;
  std::size_t size_ = 0;
  std::vector<double> values_;           // pool: kBlock values per block
  std::vector<std::uint32_t> count_;     // per position: values its block holds
  std::vector<std::uint32_t> free_;      // pool blocks given back since the last Clear (a stack)
  std::uint32_t fresh_ = 0;              // pool blocks [fresh_, end) not given out since then
  std::vector<std::uint32_t> order_;     // block positions in value order -> pool block
  std::vector<double> max_;              // per position: the block's largest value
  std::vector<std::int64_t> block_sum_;  // per pool block: the sum of its Fixed values
  std::size_t blocks_ = 0;               // positions in use
  Wide sum_ = 0, sum_sq_ = 0;
  mutable std::vector<std::uint32_t> prefix_;  // per position: values in positions [0, p]
  mutable bool indexed_ = true;
};

// How many of the k + 1 smallest of the merge of two non-decreasing sequences a(0..na) and
// b(0..nb) come from a, k < na + nb (the rest, k + 1 - i, come from b): O(log(na + nb)) calls of
// a and b.
template <class A, class B>
std::size_t SplitOfTwo(const A& a, std::size_t na, const B& b, std::size_t nb,
                       std::size_t k) noexcept {
  std::size_t lo = k + 1 > nb ? k + 1 - nb : 0;
  std::size_t hi = k + 1 < na ? k + 1 : na;
  while (true) {
    const std::size_t i = lo + (hi - lo) / 2;
    const std::size_t j = k + 1 - i;
    if (i < na && j > 0 && b(j - 1) > a(i)) {
      lo = i + 1;  // a(i) is among the k + 1 smallest: take more of a
    } else if (i > 0 && j < nb && a(i - 1) > b(j)) {
      hi = i - 1;  // b(j) is: take fewer of a
    } else {
      return i;
    }
  }
}

// The k-th smallest (0-based) of the merge of two non-decreasing sequences, k < na + nb.
template <class A, class B>
double KthOfTwo(const A& a, std::size_t na, const B& b, std::size_t nb, std::size_t k) noexcept {
  const std::size_t i = SplitOfTwo(a, na, b, nb, k);
  const std::size_t j = k + 1 - i;
  if (i == 0) return b(j - 1);
  if (j == 0) return a(i - 1);
  const double x = a(i - 1), y = b(j - 1);
  return x > y ? x : y;
}

// The k-th and the (k - 1)-th smallest of the same merge, 1 <= k < na + nb, for the price of
// one search: the k + 1 smallest less their largest are the k smallest.
template <class A, class B>
void KthPairOfTwo(const A& a, std::size_t na, const B& b, std::size_t nb, std::size_t k,
                  double* kth, double* before) noexcept {
  const std::size_t i = SplitOfTwo(a, na, b, nb, k);
  const std::size_t j = k + 1 - i;
  // The largest of a's i and b's j values is the k-th; the next one is the largest of what is
  // left when it is taken away.
  const bool from_a = j == 0 || (i > 0 && a(i - 1) > b(j - 1));
  const std::size_t ia = from_a ? i - 1 : i, jb = from_a ? j : j - 1;
  *kth = from_a ? a(i - 1) : b(j - 1);
  if (ia == 0) {
    *before = b(jb - 1);
  } else if (jb == 0) {
    *before = a(ia - 1);
  } else {
    const double x = a(ia - 1), y = b(jb - 1);
    *before = x > y ? x : y;
  }
}

// How many of a non-decreasing sequence f(0..n) are <= limit.
template <class F>
std::size_t CountAtMost(const F& f, std::size_t n, double limit) noexcept {
  std::size_t lo = 0, hi = n;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (f(mid) <= limit) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

}  // namespace imupos::core
