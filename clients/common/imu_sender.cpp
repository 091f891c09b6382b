#include "common/imu_sender.hpp"

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <thread>

#include "imupos/cli/program.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/partitions.hpp"
#include "imupos/idl/imuposPubSubTypes.h"

namespace imupos::clients {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// How often the wait for a reader looks at the match.
constexpr auto kMatchPoll = std::chrono::milliseconds(20);
// With wait_when_full: how long one write() waits for room before the stop flag is looked at and
// the write is tried again.
const eprosima::fastrtps::Duration_t kFullWait(0, 200'000'000);
// The heartbeat period of a writer that waits when full.
const eprosima::fastrtps::Duration_t kFullHeartbeat(0, 10'000'000);
// A write that took longer than this waited for room (an unhindered one takes tens of µs).
constexpr double kWaitedS = 1e-3;

}  // namespace

ImuSender::ImuSender(const ImuSenderOptions& options, const std::vector<std::string>& ids)
    : ids_(ids),
      batch_(options.batch),
      wait_when_full_(options.wait_when_full),
      topic_(batch_ > 0 ? dds::kImuBatchTopic : dds::kImuTopic),
      batches_(ids.size()) {
  try {
    dds::LoadQosProfiles(options.dds.qos.empty() ? dds::DefaultQosFile() : options.dds.qos);
    participant_.emplace(static_cast<int>(options.dds.domain), options.dds.dds_profile,
                         options.participant_name, SecurityFilesOf(options.dds.security),
                         InterfacesOf(options.dds));
    dds::Participant& p = *participant_;
    // The fleet's filter class is not registered here, on purpose: with it Fast DDS 2.9.1 filters
    // on the writer's side, and readings of a member's new share were lost after membership
    // changes (docs/scaling.md, "Writer-side filtering"). The members filter on their side.
    const char* profile = batch_ > 0 ? dds::kProfileImuBatchWriter : dds::kProfileImuWriter;
    fdds::Topic* topic = batch_ > 0
                             ? p.MakeTopic(dds::kImuBatchTopic, new msg::ImuBatchPubSubType())
                             : p.MakeTopic(dds::kImuTopic, new msg::ImuPubSubType());
    fdds::DataWriterQos qos = p.WriterQos(profile);
    if (wait_when_full_) {
      // KEEP_ALL keeps every reading until every reader acknowledged it; the profile's
      // max_samples_per_instance bounds how many of one device may wait for that.
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      qos.reliability().max_blocking_time = kFullWait;
      // A full writer waits for acknowledgements, and a reader sends them when a heartbeat
      // asks: at Fast DDS's default period (3 s) every full history stalled the stream for
      // seconds (measured: 16.5 k readings took 192 s). A short period keeps it moving.
      qos.reliable_writer_qos().times.heartbeatPeriod = kFullHeartbeat;
    }
    if (!options.device_partitions) {
      writers_.push_back(p.MakeWriterWithQos(topic, qos, profile));
    }
    for (std::size_t d = 0; options.device_partitions && d < ids.size(); ++d) {
      const std::string partition = options.partition.value_or(dds::DevicePartition(ids[d]));
      fdds::Publisher* publisher = p.MakePublisher(
          partition.empty() ? std::vector<std::string>{} : std::vector<std::string>{partition});
      writers_.push_back(
          p.MakeWriterWithQos(topic, qos, profile, nullptr, fdds::StatusMask::none(), publisher));
    }
  } catch (const dds::DdsError& e) {
    throw cli::Failure(kExitDds, std::string("DDS set-up failed: ") + e.what());
  }
  for (std::size_t d = 0; d < ids.size(); ++d) {
    batches_[d].device_id(ids[d]);
    batches_[d].readings().reserve(batch_);
  }
}

ImuSender::Match ImuSender::WaitForReader(double wait_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (true) {
    std::size_t matched = 0;
    for (fdds::DataWriter* writer : writers_) {
      fdds::PublicationMatchedStatus status;
      writer->get_publication_matched_status(status);
      if (status.current_count > 0) ++matched;
    }
    if (matched == writers_.size()) return Match::kMatched;
    if (cli::StopRequested()) return Match::kStopped;
    if (std::chrono::steady_clock::now() >= end) return Match::kTimedOut;
    std::this_thread::sleep_for(kMatchPoll);
  }
}

bool ImuSender::Send(std::size_t d, const core::ImuSample& sample, std::uint64_t seq) {
  if (batch_ == 0) {
    single_.device_id(ids_[d]);
    dds::ToMsg(sample, seq, &single_.reading());
    return Write(d, &single_, 1);
  }
  auto& readings = batches_[d].readings();
  readings.emplace_back();
  dds::ToMsg(sample, seq, &readings.back());
  if (readings.size() < batch_) return true;
  const bool ok = Write(d, &batches_[d], readings.size());
  readings.clear();
  return ok;
}

void ImuSender::Flush() {
  for (std::size_t d = 0; d < batches_.size(); ++d) {
    auto& b = batches_[d];
    if (!b.readings().empty()) Write(d, &b, b.readings().size());
  }
}

bool ImuSender::Acknowledged(double wait_s) {
  // The writers one after another, each within what is left of wait_s.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  for (fdds::DataWriter* writer : writers_) {
    const double left_s =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(left_s > 0 ? left_s : 0)) !=
        ReturnCode_t::RETCODE_OK) {
      return false;
    }
  }
  return true;
}

bool ImuSender::Write(std::size_t d, void* data, std::size_t readings) {
  fdds::DataWriter* writer = writers_[writers_.size() == 1 ? 0 : d];
  const auto start = std::chrono::steady_clock::now();
  bool ok = false;
  while (true) {
    const ReturnCode_t rc = writer->write(data, fdds::HANDLE_NIL);
    if (rc == ReturnCode_t::RETCODE_OK) {
      ok = true;
      break;
    }
    // A KEEP_ALL writer whose history is full waits max_blocking_time, then gives up with one
    // of these: the readers have not acknowledged enough yet. Try again unless asked to stop.
    const bool full =
        rc == ReturnCode_t::RETCODE_TIMEOUT || rc == ReturnCode_t::RETCODE_OUT_OF_RESOURCES;
    if (!wait_when_full_ || !full || cli::StopRequested()) break;
  }
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (wait_when_full_ && took_s > kWaitedS) {
    ++waits_;
    wait_s_ += took_s;
  }
  if (!ok) {
    ++failures_;
    return false;
  }
  ++messages_;
  samples_ += readings;
  return true;
}

}  // namespace imupos::clients
