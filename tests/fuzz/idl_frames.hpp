// The input of the IDL fuzz target (idl_fuzz.cpp) and its seeds (fuzz_prepare.cpp): a run of
// frames, each what one DDS DATA message brings the service on imupos/imu or imupos/imu_batch.
//
//   frame   = flags (1 byte), clock (1 byte), size (2 bytes, little endian), payload (size bytes)
//   flags   bit 0: the topic (0 imupos/imu, 1 imupos/imu_batch)
//           bits 1-2: which of four writers sent it
//           bit 3: that writer then leaves DDS (the service's reader is unmatched from it)
//           bit 4: the worker is busy: nothing is taken off the queue after this frame
//   clock   the service clock advances by clock * clock ms before the frame (up to 65 s: the
//           stale and release times of service.stale_after_s and service.release_after_s)
//   payload the serialized payload as a DataReader holds it: the 4-byte CDR encapsulation header,
//           then the message in CDR; the last frame's payload is cut to the bytes that are left
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace imupos::fuzz {

struct Frame {
  bool batch = false;
  unsigned writer = 0;  // 0..3
  bool writer_leaves = false;
  bool worker_busy = false;
  std::int64_t advance_ns = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;
};

constexpr std::uint8_t kFrameBatch = 1u << 0;
constexpr unsigned kFrameWriterShift = 1;
constexpr std::uint8_t kFrameWriterLeaves = 1u << 3;
constexpr std::uint8_t kFrameWorkerBusy = 1u << 4;
constexpr std::size_t kFrameHeaderSize = 4;

// Takes the next frame off the front of data; false when fewer bytes than a header are left.
inline bool NextFrame(const std::uint8_t** data, std::size_t* size, Frame* frame) {
  if (*size < kFrameHeaderSize) return false;
  const std::uint8_t* p = *data;
  frame->batch = (p[0] & kFrameBatch) != 0;
  frame->writer = (p[0] >> kFrameWriterShift) & 3u;
  frame->writer_leaves = (p[0] & kFrameWriterLeaves) != 0;
  frame->worker_busy = (p[0] & kFrameWorkerBusy) != 0;
  frame->advance_ns = static_cast<std::int64_t>(p[1]) * p[1] * 1'000'000;
  std::size_t n = static_cast<std::size_t>(p[2]) | (static_cast<std::size_t>(p[3]) << 8);
  const std::size_t left = *size - kFrameHeaderSize;
  if (n > left) n = left;
  frame->payload = p + kFrameHeaderSize;
  frame->size = n;
  *data += kFrameHeaderSize + n;
  *size -= kFrameHeaderSize + n;
  return true;
}

// Appends one frame (payload at most 65535 bytes).
inline void AppendFrame(std::uint8_t flags, std::uint8_t clock,
                        const std::vector<std::uint8_t>& payload, std::vector<std::uint8_t>* out) {
  out->push_back(flags);
  out->push_back(clock);
  out->push_back(static_cast<std::uint8_t>(payload.size() & 0xffu));
  out->push_back(static_cast<std::uint8_t>((payload.size() >> 8) & 0xffu));
  out->insert(out->end(), payload.begin(), payload.end());
}

}  // namespace imupos::fuzz
