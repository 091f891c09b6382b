#include "imupos/runtime/sample_queue.hpp"

#include <algorithm>
#include <limits>

namespace imupos::runtime {

namespace {
// Buckets per device held: collisions of distinct ids stay rare.
constexpr std::size_t kBucketsPerDevice = 4;
}  // namespace

SampleQueue::SampleQueue(std::size_t capacity, std::size_t devices)
    : ring_(capacity), buckets_(std::max<std::size_t>(devices, 1) * kBucketsPerDevice) {
  pending_.reserve(buckets_.size());
}

bool SampleQueue::Push(const QueuedSample& entry) noexcept { return PushMany(&entry, 1) == 0; }

bool SampleQueue::Admit(QueuedSample& entry) noexcept {
  if (entry.writer_gone) return !ring_.full();  // a marker, not a device's reading
  entry.bucket = static_cast<std::uint32_t>(DeviceKeyHash{}(entry.device) % buckets_.size());
  Bucket& bucket = buckets_[entry.bucket];
  // Shared by the devices with readings queued (this one included) and one more: a share is always
  // left for a device that has none queued yet (a burster alone holds at most half the ring).
  const std::size_t sharing = active_buckets_ + (bucket.queued == 0 ? 1 : 0) + 1;
  const bool over_share = bucket.queued >= std::max<std::size_t>(ring_.capacity() / sharing, 1);
  if (ring_.full() || over_share) {  // never overwrite: the newest are dropped and counted
    if (over_share && !ring_.full()) share_drops_.fetch_add(1, std::memory_order_relaxed);
    if (bucket.pending_drops == 0 || bucket.pending_device == entry.device) {
      if (bucket.pending_drops == 0 && pending_.size() < pending_.capacity()) {
        pending_.push_back(entry.bucket);
      }
      bucket.pending_device = entry.device;
      bucket.pending_writer = entry.writer;
      bucket.pending_seq = entry.seq;
      if (bucket.pending_drops < std::numeric_limits<std::uint32_t>::max()) ++bucket.pending_drops;
    }
    return false;
  }
  entry.dropped_before = 0;
  if (bucket.pending_drops > 0 && bucket.pending_device == entry.device) {
    entry.dropped_before = bucket.pending_drops;
    bucket.pending_drops = 0;
  }
  if (bucket.queued++ == 0) ++active_buckets_;
  return true;
}

std::size_t SampleQueue::PushMany(const QueuedSample* entries, std::size_t count) noexcept {
  if (ReceiveStepper* stepper = stepper_.load(std::memory_order_acquire)) {
    if (count > 0 && stepper->TryStep(entries, count)) return 0;
  }
  std::size_t dropped = 0;
  bool was_empty = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    was_empty = ring_.empty();
    for (std::size_t i = 0; i < count; ++i) {
      QueuedSample entry = entries[i];
      if (!Admit(entry)) {
        ++dropped;
        continue;
      }
      ring_.PushBack(entry);
    }
    if (ring_.size() > high_water_.load(std::memory_order_relaxed)) {
      high_water_.store(ring_.size(), std::memory_order_relaxed);
    }
    depth_.store(ring_.size(), std::memory_order_relaxed);
  }
  if (dropped > 0) overflow_.fetch_add(dropped, std::memory_order_relaxed);
  // The worker only waits when the ring is empty: a notification is needed on that edge only.
  if (was_empty && dropped < count) ready_.notify_one();
  return dropped;
}

std::size_t SampleQueue::PopUntil(std::vector<QueuedSample>* out,
                                  std::chrono::steady_clock::time_point deadline,
                                  std::chrono::nanoseconds spin) {
  if (spin > std::chrono::nanoseconds::zero() && depth_.load(std::memory_order_acquire) == 0) {
    const auto spin_end = std::min(deadline, std::chrono::steady_clock::now() + spin);
    while (depth_.load(std::memory_order_acquire) == 0 &&
           !woken_hint_.load(std::memory_order_acquire) &&
           std::chrono::steady_clock::now() < spin_end) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
  }
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait_until(lock, deadline, [this] { return !ring_.empty() || woken_; });
  woken_ = false;
  woken_hint_.store(false, std::memory_order_relaxed);
  const std::size_t n = std::min(ring_.size(), out->size());
  for (std::size_t i = 0; i < n; ++i) {
    QueuedSample& entry = (*out)[i];
    entry = ring_.front();
    ring_.PopFront();
    if (!entry.writer_gone && --buckets_[entry.bucket].queued == 0) --active_buckets_;
  }
  depth_.store(ring_.size(), std::memory_order_relaxed);
  in_flight_ += n;
  // Drops not handed over with a later reading (the device sent none since: the end of a burst)
  // go out on their own, so that every drop counts on its device.
  std::size_t k = n;
  while (k < out->size() && !pending_.empty()) {
    Bucket& bucket = buckets_[pending_.back()];
    pending_.pop_back();
    if (bucket.pending_drops == 0) continue;  // handed over with a reading meanwhile
    QueuedSample& entry = (*out)[k++];
    entry = QueuedSample{};
    entry.device = bucket.pending_device;
    entry.writer = bucket.pending_writer;
    entry.seq = bucket.pending_seq;
    entry.drops_only = true;
    entry.dropped_before = bucket.pending_drops;
    bucket.pending_drops = 0;
    ++in_flight_;
  }
  return k;
}

bool SampleQueue::Quiet() noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!ring_.empty() || in_flight_ > 0) return false;
  for (const std::uint32_t b : pending_) {
    if (buckets_[b].pending_drops > 0) return false;
  }
  return true;
}

void SampleQueue::Finished(std::size_t count) noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  in_flight_ -= std::min(count, in_flight_);
}

void SampleQueue::Wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
    woken_hint_.store(true, std::memory_order_release);
  }
  ready_.notify_one();
}

}  // namespace imupos::runtime
