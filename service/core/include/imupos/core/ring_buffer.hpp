// RingBuffer<T>: the last `capacity` values pushed, oldest first. The one ring of the core (the
// stillness window, the rest window, the onset history). Storage is allocated once, at
// construction; pushing, popping and clearing never allocate.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace imupos::core {

// Rings sized by time (a detector's window, the onset history) hold samples at rates up to this;
// above it they hold fewer seconds.
inline constexpr double kMaxRateHz = 4000.0;

// T: a value type whose copy does not allocate or throw (samples, vectors, quaternions).
template <class T>
class RingBuffer {
 public:
  // A capacity of 0 is taken as 1: a ring always holds its newest value.
  explicit RingBuffer(std::size_t capacity) : slots_(std::max<std::size_t>(capacity, 1)) {}

  std::size_t capacity() const noexcept { return slots_.size(); }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == slots_.size(); }

  // Appends value as the newest; when full, it takes the place of the oldest.
  void PushBack(const T& value) noexcept {
    if (full()) {
      slots_[first_] = value;
      first_ = Wrap(first_ + 1);
      return;
    }
    slots_[Wrap(first_ + size_)] = value;
    ++size_;
  }
  // Drops the oldest value. Not empty() is the caller's to check.
  void PopFront() noexcept {
    first_ = Wrap(first_ + 1);
    --size_;
  }
  void Clear() noexcept { first_ = size_ = 0; }

  // i = 0 is the oldest, size() - 1 the newest. i < size() is the caller's to check.
  T& operator[](std::size_t i) noexcept { return slots_[Wrap(first_ + i)]; }
  const T& operator[](std::size_t i) const noexcept { return slots_[Wrap(first_ + i)]; }
  T& front() noexcept { return (*this)[0]; }
  const T& front() const noexcept { return (*this)[0]; }
  T& back() noexcept { return (*this)[size_ - 1]; }
  const T& back() const noexcept { return (*this)[size_ - 1]; }

 private:
  // i < 2 * capacity() for every index formed above, so one subtraction wraps it.
  std::size_t Wrap(std::size_t i) const noexcept {
    return i < slots_.size() ? i : i - slots_.size();
  }

  std::vector<T> slots_;
  std::size_t first_ = 0;  // slot of the oldest value
  std::size_t size_ = 0;
};

}  // namespace imupos::core
