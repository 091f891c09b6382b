#include "headset/sender.hpp"

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <thread>

#include "imupos/cli/program.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/idl/imuposPubSubTypes.h"

namespace imupos::headset {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// How often the wait for a reader looks at the match.
constexpr auto kMatchPoll = std::chrono::milliseconds(20);

}  // namespace

Sender::Sender(const Options& options, const std::vector<std::string>& ids)
    : ids_(ids),
      batch_(static_cast<std::size_t>(options.batch)),
      topic_(batch_ > 0 ? dds::kImuBatchTopic : dds::kImuTopic),
      batches_(ids.size()) {
  try {
    dds::LoadQosProfiles(options.dds.qos.empty() ? dds::DefaultQosFile() : options.dds.qos);
    participant_.emplace(static_cast<int>(options.dds.domain), options.dds.dds_profile,
                         "imupos-headset");
    dds::Participant& p = *participant_;
    writer_ = batch_ > 0
                  ? p.MakeWriter(p.MakeTopic(dds::kImuBatchTopic, new msg::ImuBatchPubSubType()),
                                 dds::kProfileImuBatchWriter)
                  : p.MakeWriter(p.MakeTopic(dds::kImuTopic, new msg::ImuPubSubType()),
                                 dds::kProfileImuWriter);
  } catch (const dds::DdsError& e) {
    throw cli::Failure(kExitDds, std::string("DDS set-up failed: ") + e.what());
  }
  for (std::size_t d = 0; d < ids.size(); ++d) {
    batches_[d].device_id(ids[d]);
    batches_[d].readings().reserve(batch_);
  }
}

Sender::Match Sender::WaitForReader(double wait_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (true) {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    if (status.current_count > 0) return Match::kMatched;
    if (cli::StopRequested()) return Match::kStopped;
    if (std::chrono::steady_clock::now() >= end) return Match::kTimedOut;
    std::this_thread::sleep_for(kMatchPoll);
  }
}

void Sender::Send(std::size_t d, const core::ImuSample& sample, std::uint64_t seq) {
  if (batch_ == 0) {
    single_.device_id(ids_[d]);
    dds::ToMsg(sample, seq, &single_.reading());
    Write(&single_, 1);
    return;
  }
  auto& readings = batches_[d].readings();
  readings.emplace_back();
  dds::ToMsg(sample, seq, &readings.back());
  if (readings.size() == batch_) {
    Write(&batches_[d], readings.size());
    readings.clear();
  }
}

void Sender::Flush() {
  for (auto& b : batches_) {
    if (!b.readings().empty()) Write(&b, b.readings().size());
  }
}

bool Sender::Acknowledged() {
  return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) ==
         ReturnCode_t::RETCODE_OK;
}

void Sender::Write(void* data, std::size_t readings) {
  if (writer_->write(data, fdds::HANDLE_NIL) == ReturnCode_t::RETCODE_OK) {
    ++messages_;
    samples_ += readings;
  } else {
    ++failures_;
  }
}

}  // namespace imupos::headset
