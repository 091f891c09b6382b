// The hand-over between Fast DDS's receive threads and the service's worker: a bounded ring of
// preallocated entries. Push never blocks and never allocates: when the ring is full the sample
// is dropped and counted (the worker also sees the hole as a sequence gap of that device).
//
// Fair under overload: a device may hold at most an equal share of the ring, capacity / (the
// devices with readings queued, itself included, plus one), so that one device's burst is dropped
// on that device while the others keep their readings, and a share is always left for a device
// with nothing queued yet (a burster alone holds at most half the ring). Devices are
// told apart by a hash of their id into fixed buckets (several per max_devices); two devices that
// share a bucket share its share. The readings dropped for a device are handed to the worker with
// its next queued reading (QueuedSample::dropped_before), so that they count on that device.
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
  // Its message's DDS transit: the listener's wall clock minus the writer's source timestamp
  // (the status's TimingSplit::dds_in).
  std::int64_t transit_ns = 0;
  // Not a reading: `writer` left DDS (its reader side was unmatched); the devices it owned may be
  // taken over by another writer at once.
  bool writer_gone = false;
  // Set by the queue: this device's readings it dropped since the last one it queued. With
  // drops_only the entry carries no reading, only these drops (the device sent nothing since),
  // and writer and seq are those of the newest reading dropped.
  std::uint32_t dropped_before = 0;
  bool drops_only = false;
  std::uint32_t bucket = 0;  // the queue's fair-share bucket of the device
};

// What takes a reading on the thread that brought it instead of queueing it
// (service.step_on_receive: the worker, when it is idle). Called with the readings of one
// message, in order; true when it took them all, false when they are to be queued.
class ReceiveStepper {
 public:
  virtual ~ReceiveStepper() = default;
  virtual bool TryStep(const QueuedSample* entries, std::size_t count) = 0;
};

class SampleQueue {
 public:
  // devices: how many the service holds (service.max_devices): the buckets for the fair share.
  explicit SampleQueue(std::size_t capacity, std::size_t devices = 64);

  // From any thread. Returns false (and counts an overflow) when full.
  bool Push(const QueuedSample& entry) noexcept;
  // Several entries under one lock (a batch message). Returns how many were dropped.
  std::size_t PushMany(const QueuedSample* entries, std::size_t count) noexcept;

  // Worker side: moves up to out->size() entries into out, waiting until at least one is there or
  // deadline passes (or Wake() is called). Returns how many were moved.
  // spin: how long to poll the empty ring (no lock, no sleep) before waiting on the condition
  // variable; a reading pushed meanwhile is taken without a wake-up.
  std::size_t PopUntil(std::vector<QueuedSample>* out,
                       std::chrono::steady_clock::time_point deadline,
                       std::chrono::nanoseconds spin = std::chrono::nanoseconds::zero());
  void Wake();

  // service.step_on_receive: Push and PushMany first offer their readings to stepper (nullptr:
  // none), which may take them only while Quiet(). Set by the worker while it runs.
  void SetReceiveStepper(ReceiveStepper* stepper) noexcept {
    stepper_.store(stepper, std::memory_order_release);
  }
  // No reading waits in the ring or in the worker's hands (taken by PopUntil, not yet Finished),
  // and no drop waits to be handed over: a reading taken now cannot overtake one before it.
  bool Quiet() noexcept;
  // Worker side: the entries of the last PopUntil are processed.
  void Finished(std::size_t count) noexcept;

  std::uint64_t overflow_count() const noexcept {
    return overflow_.load(std::memory_order_relaxed);
  }
  std::size_t capacity() const noexcept { return ring_.capacity(); }
  std::size_t high_water() const noexcept { return high_water_.load(std::memory_order_relaxed); }
  // Entries waiting now (as of the last push or pop), for any thread: no lock taken.
  std::size_t size() const noexcept { return depth_.load(std::memory_order_relaxed); }
  // Of overflow_count(): the drops because a device was over its share (the ring not full).
  std::uint64_t share_drops() const noexcept {
    return share_drops_.load(std::memory_order_relaxed);
  }

 private:
  struct Bucket {
    std::uint32_t queued = 0;         // readings of its devices in the ring
    std::uint32_t pending_drops = 0;  // dropped for pending_device, not yet handed over
    DeviceKey pending_device;
    WriterId pending_writer{};  // the newest of them: its writer and sequence number
    std::uint64_t pending_seq = 0;
  };
  // Under mutex_: whether this entry is queued (false: dropped and counted).
  bool Admit(QueuedSample& entry) noexcept;

  core::RingBuffer<QueuedSample> ring_;  // oldest first: the next to pop is front()
  std::vector<Bucket> buckets_;
  std::size_t active_buckets_ = 0;      // buckets with readings queued
  std::vector<std::uint32_t> pending_;  // buckets that may hold drops not yet handed over
  bool woken_ = false;
  std::size_t in_flight_ = 0;  // under mutex_: taken by PopUntil, not yet Finished
  std::atomic<ReceiveStepper*> stepper_{nullptr};
  std::atomic<bool> woken_hint_{false};  // woken_, for a spinning PopUntil (no lock)
  std::mutex mutex_;
  std::condition_variable ready_;
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<std::size_t> high_water_{0};
  std::atomic<std::size_t> depth_{0};
  std::atomic<std::uint64_t> share_drops_{0};
};

}  // namespace imupos::runtime
