// imupos-bridge's run: the writer, the wait for the service's reader, then the readings of one
// device from text lines or from OSC, each written as it comes (waiting while the service is
// behind), and the summary.
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridge/line_format.hpp"
#include "bridge/line_reader.hpp"
#include "bridge/options.hpp"
#include "bridge/osc_source.hpp"
#include "common/imu_sender.hpp"
#include "imupos/cli/program.hpp"
#include "imupos/cli/stop_signal.hpp"

namespace imupos::bridge {
namespace {

using clients::ImuSender;
using Clock = std::chrono::steady_clock;

// How often the OSC loop looks at the stop flag when no packet arrives.
constexpr int kOscPollMs = 100;
// The largest UDP payload.
constexpr std::size_t kMaxPacket = 65536;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string Plural(std::uint64_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// What the sender did, for the summary.
std::string SentText(const ImuSender& sender, const std::string& device, double elapsed_s) {
  char text[256];
  std::snprintf(text, sizeof text,
                "%s sent as device %s on %s in %.2f s (%.0f readings/s), %s, %s waited for the "
                "service (%.2f s)",
                Plural(sender.samples(), "reading").c_str(), device.c_str(), sender.topic(),
                elapsed_s,
                elapsed_s > 0.0 ? static_cast<double>(sender.samples()) / elapsed_s : 0.0,
                Plural(sender.failures(), "write failure").c_str(),
                Plural(sender.waits(), "write").c_str(), sender.wait_s());
  return text;
}

// Sets the sender up and waits for the service's reader: 0 matched, else the exit code.
int Connect(const Options& options, ImuSender* sender) {
  std::fprintf(stderr, "imupos-bridge: waiting up to %.0f s for a reader of %s on domain %ld\n",
               options.wait_s, sender->topic(), options.dds.domain);
  const ImuSender::Match match = sender->WaitForReader(options.wait_s);
  if (match == ImuSender::Match::kStopped) return kExitStopped;
  if (match == ImuSender::Match::kTimedOut) {
    std::fprintf(stderr,
                 "imupos-bridge: no reader of %s matched within %.0f s (is imupos-service "
                 "running on domain %ld with the same QoS file?)\n",
                 sender->topic(), options.wait_s, options.dds.domain);
    return kExitFailed;
  }
  std::fprintf(stderr, "imupos-bridge: matched the service's reader of %s\n", sender->topic());
  return 0;
}

// --- Line mode ---

struct LineCounts {
  std::uint64_t lines = 0;
  std::uint64_t headers = 0;
  std::uint64_t skipped = 0;  // blank or comment
  std::array<std::uint64_t, static_cast<std::size_t>(LineError::kCount)> rejected{};
  std::uint64_t rejected_total() const {
    std::uint64_t n = 0;
    for (auto r : rejected) n += r;
    return n;
  }
};

void ReportBadLine(std::uint64_t line, LineError error, const std::string& detail,
                   std::uint64_t bad_so_far) {
  if (bad_so_far <= kReportedBadLines) {
    std::fprintf(stderr, "imupos-bridge: line %llu rejected: %s%s%s\n",
                 static_cast<unsigned long long>(line), ToString(error), detail.empty() ? "" : ": ",
                 detail.c_str());
  }
  if (bad_so_far == kReportedBadLines) {
    std::fprintf(stderr, "imupos-bridge: further rejected lines are only counted\n");
  }
}

std::string RejectedText(const LineCounts& c) {
  std::string text = Plural(c.rejected_total(), "line") + " rejected";
  std::string reasons;
  for (std::size_t e = 0; e < c.rejected.size(); ++e) {
    if (c.rejected[e] == 0) continue;
    reasons += (reasons.empty() ? "" : ", ") + std::to_string(c.rejected[e]) + " " +
               ToString(static_cast<LineError>(e));
  }
  return reasons.empty() ? text : text + " (" + reasons + ")";
}

int RunLines(const Options& options) {
  const std::vector<std::string> ids{options.device_id};
  ImuSender sender({options.dds, 0, "imupos-bridge", true, false, std::nullopt}, ids);
  if (const int code = Connect(options, &sender); code != 0) return code;

  const bool from_stdin = options.input.empty();
  const std::string name = from_stdin ? "stdin" : options.input;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(nullptr, &std::fclose);
  if (!from_stdin) {
    std::fprintf(stderr, "imupos-bridge: opening %s (a FIFO waits for its writer)\n", name.c_str());
    file.reset(std::fopen(options.input.c_str(), "r"));
    if (!file) {
      if (cli::StopRequested()) return kExitStopped;
      std::fprintf(stderr, "imupos-bridge: %s: %s\n", name.c_str(), std::strerror(errno));
      return kExitFailed;
    }
  }
  std::fprintf(stderr, "imupos-bridge: reading lines from %s as device %s\n", name.c_str(),
               options.device_id.c_str());
  LineReader reader(from_stdin ? stdin : file.get(), options.max_line_length);
  LineParser parser(options.format);
  LineCounts counts;
  std::uint64_t seq = 0;
  std::string line;
  const auto start = Clock::now();
  int code = cli::kExitOk;
  bool ended = false;
  while (!ended) {
    const LineReader::Status status = reader.Next(&line);
    switch (status) {
      case LineReader::Status::kEnd:
        ended = true;
        continue;
      case LineReader::Status::kStopped:
        code = kExitStopped;
        ended = true;
        continue;
      case LineReader::Status::kError:
        std::fprintf(stderr, "imupos-bridge: %s: read failed: %s\n", name.c_str(),
                     std::strerror(errno));
        code = kExitFailed;
        ended = true;
        continue;
      case LineReader::Status::kTooLong:
        ++counts.lines;
        ++counts.rejected[static_cast<std::size_t>(LineError::kTooLong)];
        ReportBadLine(reader.line_number(), LineError::kTooLong,
                      "over " + std::to_string(options.max_line_length) + " characters",
                      counts.rejected_total());
        continue;
      case LineReader::Status::kLine:
        ++counts.lines;
        break;
    }
    LineParser::Result r;
    try {
      r = parser.Parse(line);
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "imupos-bridge: %s line %llu: %s\n", name.c_str(),
                   static_cast<unsigned long long>(reader.line_number()), e.what());
      code = kExitFailed;
      break;
    }
    switch (r.kind) {
      case LineParser::Kind::kHeader:
        ++counts.headers;
        break;
      case LineParser::Kind::kSkipped:
        ++counts.skipped;
        break;
      case LineParser::Kind::kRejected:
        ++counts.rejected[static_cast<std::size_t>(r.error)];
        ReportBadLine(reader.line_number(), r.error, r.detail, counts.rejected_total());
        break;
      case LineParser::Kind::kReading:
        if (!sender.Send(0, r.sample, seq++) && cli::StopRequested()) {
          code = kExitStopped;
          ended = true;
        }
        break;
    }
  }
  const double elapsed_s = SecondsSince(start);
  const bool acked = sender.Acknowledged();
  std::printf(
      "imupos-bridge: %s read from %s (%llu header, %llu blank or comment, %s "
      "delimited), %s, %s, %s\n",
      Plural(counts.lines, "line").c_str(), name.c_str(),
      static_cast<unsigned long long>(counts.headers),
      static_cast<unsigned long long>(counts.skipped), ToString(parser.delimiter()),
      SentText(sender, options.device_id, elapsed_s).c_str(), RejectedText(counts).c_str(),
      acked ? "acknowledged" : "NOT acknowledged");
  std::fflush(stdout);
  if (code != cli::kExitOk) return code;
  return sender.failures() == 0 && acked ? cli::kExitOk : kExitFailed;
}

// --- OSC mode ---

int RunOsc(const Options& options) {
  std::unique_ptr<OscSocket> socket;
  try {
    socket = std::make_unique<OscSocket>(options.osc_bind, options.osc_port);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "imupos-bridge: %s\n", e.what());
    return kExitFailed;
  }
  const std::vector<std::string> ids{options.device_id};
  ImuSender sender({options.dds, 0, "imupos-bridge", true, false, std::nullopt}, ids);
  if (const int code = Connect(options, &sender); code != 0) return code;
  std::fprintf(stderr, "imupos-bridge: listening for OSC /sensors on UDP %s:%d as device %s\n",
               options.osc_bind.c_str(), socket->port(), options.device_id.c_str());
  std::vector<unsigned char> packet(kMaxPacket);
  std::vector<OscReading> readings;
  OscCounters counters;
  std::uint64_t seq = 0;
  std::uint64_t with_timetag = 0;
  const auto start = Clock::now();
  int code = cli::kExitOk;
  while (!cli::StopRequested()) {
    const long n = socket->Receive(packet.data(), packet.size(), kOscPollMs);
    if (n < 0) {
      std::fprintf(stderr, "imupos-bridge: UDP receive failed: %s\n", std::strerror(errno));
      code = kExitFailed;
      break;
    }
    if (n == 0) continue;
    const std::int64_t receive_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
            .count();
    readings.clear();
    DecodeOscPacket(packet.data(), static_cast<std::size_t>(n), receive_ns, &readings, &counters);
    for (const OscReading& r : readings) {
      if (r.timetag) ++with_timetag;
      sender.Send(0, r.sample, seq++);
    }
  }
  const double elapsed_s = SecondsSince(start);
  const bool acked = sender.Acknowledged();
  std::printf(
      "imupos-bridge: %s received on UDP %s:%d, %llu /sensors readings (%llu timed by "
      "their bundle, %llu by their arrival), %llu other messages ignored, %llu /sensors "
      "with bad arguments, %llu malformed; %s, %s\n",
      Plural(counters.packets, "OSC packet").c_str(), options.osc_bind.c_str(), socket->port(),
      static_cast<unsigned long long>(counters.sensors),
      static_cast<unsigned long long>(with_timetag),
      static_cast<unsigned long long>(counters.sensors - with_timetag),
      static_cast<unsigned long long>(counters.ignored),
      static_cast<unsigned long long>(counters.bad_args),
      static_cast<unsigned long long>(counters.malformed),
      SentText(sender, options.device_id, elapsed_s).c_str(),
      acked ? "acknowledged" : "NOT acknowledged");
  std::fflush(stdout);
  if (code != cli::kExitOk) return code;
  return sender.failures() == 0 && acked ? cli::kExitOk : kExitFailed;
}

}  // namespace

int Run(const Options& options) {
  return options.mode == Mode::kOsc ? RunOsc(options) : RunLines(options);
}

}  // namespace imupos::bridge
