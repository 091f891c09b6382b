// The hand-over between Fast DDS's receive threads and the service's worker: a bounded ring of
// preallocated entries. Push never blocks and never allocates: when the ring is full the sample
// is dropped and counted (the worker also sees the hole as a sequence gap of that device).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "imupos/core/ring_buffer.hpp"
#include "imupos/core/types.hpp"
#include "imupos/runtime/device_key.hpp"

namespace imupos::runtime {

struct QueuedSample {
  DeviceKey device;
  WriterId writer{};
  std::uint64_t seq = 0;
  core::ImuSample sample;
  std::int64_t received_ns = 0;  // steady clock when the listener took it
};

class SampleQueue {
 public:
  explicit SampleQueue(std::size_t capacity);

  // From any thread. Returns false (and counts an overflow) when full.
  bool Push(const QueuedSample& entry) noexcept;
  // Several entries under one lock (a batch message). Returns how many were dropped.
  std::size_t PushMany(const QueuedSample* entries, std::size_t count) noexcept;

  // Worker side: moves up to out->size() entries into out, waiting until at least one is there or
  // deadline passes (or Wake() is called). Returns how many were moved.
  std::size_t PopUntil(std::vector<QueuedSample>* out,
                       std::chrono::steady_clock::time_point deadline);
  void Wake();

  std::uint64_t overflow_count() const noexcept {
    return overflow_.load(std::memory_order_relaxed);
  }
  std::size_t capacity() const noexcept { return ring_.capacity(); }
  std::size_t high_water() const noexcept { return high_water_.load(std::memory_order_relaxed); }

 private:
  core::RingBuffer<QueuedSample> ring_;  // oldest first: the next to pop is front()
  bool woken_ = false;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<std::size_t> high_water_{0};
};

}  // namespace imupos::runtime
