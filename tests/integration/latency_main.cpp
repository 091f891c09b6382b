// imupos-latency: sample-to-pose latency between processes.
//
//   imupos-latency probe --domain D [--rate HZ] [--skip N]
//       Publishes one device ("lat") on imupos/imu in real time and subscribes to imupos/pose in
//       the same process; the latency of a reading is the steady-clock time from just before its
//       write() to the arrival of the pose carrying its seq (source_seq). The first N readings
//       (default 500) are left out as warm-up. Prints one line:
//       "latency: n=... median_us=... p99_us=... max_us=... missing=..."
//   imupos-latency relay --domain D
//       A bare relay for comparison: writes a pose for every reading straight from the reader's
//       listener (no queue, no worker, no estimator). Runs until SIGINT/SIGTERM.
//
// Exit codes: 0 done, 1 no match or no pose, 2 bad arguments.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <string>
#include <thread>
#include <vector>

#include "imupos/cli/parse.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "itest_common.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace idds = imupos::dds;
namespace msg = imupos::msg;
using eprosima::fastrtps::types::ReturnCode_t;

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Records the arrival time of each pose by its source_seq.
class PoseTimes : public fdds::DataReaderListener {
 public:
  explicit PoseTimes(std::size_t n) : arrival_ns_(n) {
    for (auto& a : arrival_ns_) a.store(0);
  }
  void on_data_available(fdds::DataReader* reader) override {
    while (reader->take_next_sample(&pose_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      const std::int64_t now = NowNs();
      const std::uint64_t seq = pose_.source_seq();
      if (seq < arrival_ns_.size()) arrival_ns_[seq].store(now);
      received_.fetch_add(1);
    }
  }
  std::int64_t arrival_ns(std::size_t seq) const { return arrival_ns_[seq].load(); }
  std::uint64_t received() const { return received_.load(); }

 private:
  std::vector<std::atomic<std::int64_t>> arrival_ns_;
  std::atomic<std::uint64_t> received_{0};
  msg::Pose pose_;
  fdds::SampleInfo info_;
};

// The bare relay: a pose per reading, written from the listener itself.
class Relay : public fdds::DataReaderListener {
 public:
  void set_writer(fdds::DataWriter* writer) { writer_ = writer; }
  void on_data_available(fdds::DataReader* reader) override {
    while (reader->take_next_sample(&imu_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      pose_.device_id(imu_.device_id());
      pose_.source_seq(imu_.reading().seq());
      pose_.t_ns(imu_.reading().t_ns());
      writer_->write(&pose_, fdds::HANDLE_NIL);
    }
  }

 private:
  fdds::DataWriter* writer_ = nullptr;
  msg::Imu imu_;
  msg::Pose pose_;
  fdds::SampleInfo info_;
};

int RunRelay(int domain) {
  Relay relay;
  idds::Participant participant(domain, imupos::testing::TestDdsProfile(), "imupos-latency-relay");
  fdds::DataWriter* writer = participant.MakeWriter(
      participant.MakeTopic(idds::kPoseTopic, new msg::PosePubSubType()), idds::kProfilePoseWriter);
  relay.set_writer(writer);
  participant.MakeReader(participant.MakeTopic(idds::kImuTopic, new msg::ImuPubSubType()),
                         idds::kProfileImuReader, &relay, fdds::StatusMask::data_available());
  while (!imupos::cli::StopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

int RunProbe(int domain, double rate_hz, std::size_t skip) {
  imupos::itest::StreamSpec spec;
  spec.device_id = "lat";
  spec.rate_hz = rate_hz;
  spec.seed = 7;
  const auto readings = imupos::itest::BuildStream(spec);
  std::vector<std::int64_t> written_ns(readings.size(), 0);
  PoseTimes times(readings.size());
  int code = 0;
  {
    idds::Participant participant(domain, imupos::testing::TestDdsProfile(),
                                  "imupos-latency-probe");
    fdds::DataWriter* writer = participant.MakeWriter(
        participant.MakeTopic(idds::kImuTopic, new msg::ImuPubSubType()), idds::kProfileImuWriter);
    fdds::DataReader* reader = participant.MakeReader(
        participant.MakeTopic(idds::kPoseTopic, new msg::PosePubSubType()),
        idds::kProfilePoseReader, &times, fdds::StatusMask::data_available());
    const bool matched = imupos::itest::WaitUntil(
        [&] {
          fdds::PublicationMatchedStatus pub;
          fdds::SubscriptionMatchedStatus sub;
          writer->get_publication_matched_status(pub);
          reader->get_subscription_matched_status(sub);
          return (pub.current_count > 0 && sub.current_count > 0) || imupos::cli::StopRequested();
        },
        std::chrono::seconds(15));
    if (!matched) {
      std::fprintf(stderr, "imupos-latency: no match\n");
      return 1;
    }
    msg::Imu imu;
    imu.device_id(spec.device_id);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < readings.size() && !imupos::cli::StopRequested(); ++k) {
      std::this_thread::sleep_until(
          start + std::chrono::duration<double>(static_cast<double>(k) / rate_hz));
      idds::ToMsg(readings[k].sample, readings[k].seq, &imu.reading());
      written_ns[k] = NowNs();
      writer->write(&imu, fdds::HANDLE_NIL);
    }
    imupos::itest::WaitUntil([&] { return times.arrival_ns(readings.size() - 1) != 0; },
                             std::chrono::seconds(5));
  }
  std::vector<double> latency_us;
  std::size_t missing = 0;
  for (std::size_t k = skip; k < readings.size(); ++k) {
    const std::int64_t arrival = times.arrival_ns(k);
    if (arrival == 0) {
      ++missing;
      continue;
    }
    latency_us.push_back(static_cast<double>(arrival - written_ns[k]) * 1e-3);
  }
  if (latency_us.empty()) {
    std::fprintf(stderr, "imupos-latency: no pose received\n");
    return 1;
  }
  std::sort(latency_us.begin(), latency_us.end());
  const std::size_t n = latency_us.size();
  std::printf("latency: n=%zu median_us=%.1f p99_us=%.1f max_us=%.1f missing=%zu rate_hz=%.0f\n", n,
              latency_us[n / 2], latency_us[(n * 99) / 100], latency_us.back(), missing, rate_hz);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: imupos-latency probe|relay --domain D [--rate HZ] [--skip N]\n");
    return 2;
  }
  const std::string mode = argv[1];
  long domain = -1;
  double rate_hz = 1000.0;
  std::size_t skip = 500;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--domain") {
      if (!imupos::cli::ParseDomainId(argv[i + 1], &domain)) domain = -1;
    } else if (k == "--rate") {
      rate_hz = std::atof(argv[i + 1]);
    } else if (k == "--skip") {
      skip = static_cast<std::size_t>(std::atol(argv[i + 1]));
    } else {
      std::fprintf(stderr, "imupos-latency: unknown argument %s\n", k.c_str());
      return 2;
    }
  }
  if (domain < 0 || rate_hz <= 0.0 || (mode != "probe" && mode != "relay")) {
    std::fprintf(stderr, "imupos-latency: bad arguments\n");
    return 2;
  }
  imupos::cli::InstallStopHandlers();
  idds::LoadQosProfiles(idds::DefaultQosFile());
  const int d = static_cast<int>(domain);
  return mode == "probe" ? RunProbe(d, rate_hz, skip) : RunRelay(d);
}
