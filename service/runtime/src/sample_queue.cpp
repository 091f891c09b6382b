#include "imupos/runtime/sample_queue.hpp"

#include <algorithm>

namespace imupos::runtime {

SampleQueue::SampleQueue(std::size_t capacity) : ring_(capacity) {}

bool SampleQueue::Push(const QueuedSample& entry) noexcept { return PushMany(&entry, 1) == 0; }

std::size_t SampleQueue::PushMany(const QueuedSample* entries, std::size_t count) noexcept {
  std::size_t dropped = 0;
  bool was_empty = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    was_empty = ring_.empty();
    for (std::size_t i = 0; i < count; ++i) {
      if (ring_.full()) {  // never overwrite: the newest are dropped and counted
        dropped = count - i;
        break;
      }
      ring_.PushBack(entries[i]);
    }
    if (ring_.size() > high_water_.load(std::memory_order_relaxed)) {
      high_water_.store(ring_.size(), std::memory_order_relaxed);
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
  ready_.wait_until(lock, deadline, [this] { return !ring_.empty() || woken_; });
  woken_ = false;
  const std::size_t n = std::min(ring_.size(), out->size());
  for (std::size_t i = 0; i < n; ++i) {
    (*out)[i] = ring_.front();
    ring_.PopFront();
  }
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
