#include "imupos/runtime/sample_queue.hpp"

#include <algorithm>

namespace imupos::runtime {

SampleQueue::SampleQueue(std::size_t capacity) : ring_(std::max<std::size_t>(capacity, 1)) {}

bool SampleQueue::Push(const QueuedSample& entry) noexcept { return PushMany(&entry, 1) == 0; }

std::size_t SampleQueue::PushMany(const QueuedSample* entries, std::size_t count) noexcept {
  std::size_t dropped = 0;
  bool was_empty = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    was_empty = size_ == 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (size_ == ring_.size()) {
        dropped = count - i;
        break;
      }
      ring_[(head_ + size_) % ring_.size()] = entries[i];
      ++size_;
    }
    if (size_ > high_water_.load(std::memory_order_relaxed)) {
      high_water_.store(size_, std::memory_order_relaxed);
    }
  }
  if (dropped > 0) overflow_.fetch_add(dropped, std::memory_order_relaxed);
  // The worker only waits when the ring is empty: a notification is needed on that edge only.
  if (was_empty && dropped < count) ready_.notify_one();
  return dropped;
}

std::size_t SampleQueue::PopUntil(std::vector<QueuedSample>* out,
                                  std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait_until(lock, deadline, [this] { return size_ > 0 || woken_; });
  woken_ = false;
  const std::size_t n = std::min(size_, out->size());
  for (std::size_t i = 0; i < n; ++i) {
    (*out)[i] = ring_[head_];
    head_ = (head_ + 1) % ring_.size();
  }
  size_ -= n;
  return n;
}

void SampleQueue::Wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
  }
  ready_.notify_one();
}

}  // namespace imupos::runtime
