// Writes what the fuzz targets start from that is better made than kept in the tree, so that it
// follows the IDL and the key table:
//   OUT/idl/*.bin   seeds of imupos_fuzz_idl: frames (idl_frames.hpp) of messages serialized with
//                   the generated types, little and big endian, well-formed and awkward
//   OUT/config.dict a libFuzzer dictionary for imupos_fuzz_config: every key of config::Spec(),
//                   its section and name, the choices, and YAML's own tokens
//   fuzz_prepare OUT
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "imupos/config/config.hpp"

// Without IMUPOS_BUILD_DDS there are no IDL types, and no IDL seeds.
#if IMUPOS_FUZZ_WITH_IDL
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "idl_frames.hpp"
#include "imupos/idl/imupos.h"
#endif

namespace imupos::fuzz {
namespace {

#if IMUPOS_FUZZ_WITH_IDL
using eprosima::fastcdr::Cdr;
using Bytes = std::vector<std::uint8_t>;

constexpr double kG = 9.80665;

// A small deterministic jitter, so that a rest looks like a sensor's (a detector may need noise).
double Jitter(std::uint64_t i, double amplitude) {
  const std::uint64_t x = (i * 6364136223846793005ull + 1442695040888963407ull) >> 33;
  return amplitude * (static_cast<double>(x % 2001) / 1000.0 - 1.0);
}

msg::ImuReading Reading(std::uint64_t seq, std::int64_t t_ns, double ax, double ay, double az,
                        double gz) {
  msg::ImuReading r;
  r.seq(seq);
  r.t_ns(t_ns);
  r.accel_m_s2().x(ax + Jitter(seq * 3, 0.004));
  r.accel_m_s2().y(ay + Jitter(seq * 3 + 1, 0.004));
  r.accel_m_s2().z(az + Jitter(seq * 3 + 2, 0.004));
  r.gyro_rad_s().x(Jitter(seq * 5, 2e-4));
  r.gyro_rad_s().y(Jitter(seq * 5 + 1, 2e-4));
  r.gyro_rad_s().z(gz + Jitter(seq * 5 + 2, 2e-4));
  r.has_temperature(seq % 2 == 0);
  r.temperature_c(25.0f);
  return r;
}

// A rest, a push forward and back with a turn, a rest: rate_hz readings a second from t0.
std::vector<msg::ImuReading> Move(std::uint64_t seq0, std::int64_t t0_ns, int rate_hz,
                                  double seconds) {
  std::vector<msg::ImuReading> out;
  const int n = static_cast<int>(seconds * rate_hz);
  const std::int64_t step_ns = 1'000'000'000 / rate_hz;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    double ax = 0.0;
    double gz = 0.0;
    if (t >= 1.0 && t < 1.25) ax = 1.5;
    if (t >= 1.25 && t < 1.5) ax = -1.5;
    if (t >= 1.0 && t < 1.5) gz = 0.4;
    out.push_back(
        Reading(seq0 + static_cast<std::uint64_t>(i), t0_ns + i * step_ns, ax, 0.0, kG, gz));
  }
  return out;
}

// The serialized payload as a DataReader holds it: encapsulation header, then the message.
template <class Fill>
Bytes Payload(Cdr::Endianness endianness, Fill fill) {
  std::vector<char> buffer(1 << 16);
  eprosima::fastcdr::FastBuffer fast_buffer(buffer.data(), buffer.size());
  Cdr cdr(fast_buffer, endianness, Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  fill(cdr);
  const auto* begin = reinterpret_cast<const std::uint8_t*>(buffer.data());
  return Bytes(begin, begin + cdr.getSerializedDataLength());
}

// device_id is written as a plain CDR string: the wire may carry more than the IDL's 15.
Bytes ImuPayload(const std::string& device_id, const msg::ImuReading& reading,
                 Cdr::Endianness endianness = Cdr::LITTLE_ENDIANNESS) {
  return Payload(endianness, [&](Cdr& cdr) {
    cdr << device_id;
    reading.serialize(cdr);
  });
}

Bytes BatchPayload(const std::string& device_id, const std::vector<msg::ImuReading>& readings,
                   Cdr::Endianness endianness = Cdr::LITTLE_ENDIANNESS) {
  return Payload(endianness, [&](Cdr& cdr) {
    cdr << device_id;
    cdr << static_cast<std::uint32_t>(readings.size());
    for (const msg::ImuReading& r : readings) r.serialize(cdr);
  });
}

std::uint8_t Flags(bool batch, unsigned writer, std::uint8_t extra = 0) {
  return static_cast<std::uint8_t>((batch ? kFrameBatch : 0) |
                                   ((writer & 3u) << kFrameWriterShift) | extra);
}

// Batches of `per_batch` readings, one frame each, the clock a little on per frame.
void AppendBatches(const std::string& id, unsigned writer, const std::vector<msg::ImuReading>& all,
                   std::size_t per_batch, Bytes* out, std::uint8_t extra = 0) {
  for (std::size_t begin = 0; begin < all.size(); begin += per_batch) {
    const std::size_t end = std::min(all.size(), begin + per_batch);
    const std::vector<msg::ImuReading> part(all.begin() + static_cast<std::ptrdiff_t>(begin),
                                            all.begin() + static_cast<std::ptrdiff_t>(end));
    AppendFrame(Flags(true, writer, extra), 15, BatchPayload(id, part), out);
  }
}

bool Write(const std::filesystem::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

bool WriteIdlSeeds(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  bool ok = true;
  const std::int64_t t0 = 5'000'000'000;
  {  // One reading at rest.
    Bytes seed;
    AppendFrame(Flags(false, 0), 1, ImuPayload("headset-0", Reading(1, t0, 0, 0, kG, 0)), &seed);
    ok &= Write(dir / "imu_single.bin", seed);
  }
  {  // Single readings at 200 Hz: 0.4 s of rest, enough to align.
    Bytes seed;
    for (const msg::ImuReading& r : Move(100, t0, 200, 0.4)) {
      AppendFrame(Flags(false, 0), 2, ImuPayload("headset-0", r), &seed);
    }
    ok &= Write(dir / "imu_stream_rest.bin", seed);
  }
  {  // Batches at 100 Hz: rest, move, rest (2.5 s), 50 readings a message.
    Bytes seed;
    AppendBatches("headset-0", 0, Move(1, t0, 100, 2.5), 50, &seed);
    ok &= Write(dir / "batch_rest_move_rest.bin", seed);
  }
  {  // The same as one big-endian message of 64 readings.
    Bytes seed;
    std::vector<msg::ImuReading> readings = Move(1, t0, 100, 0.64);
    AppendFrame(Flags(true, 1), 3, BatchPayload("robot-17", readings, Cdr::BIG_ENDIANNESS), &seed);
    ok &= Write(dir / "batch_big_endian.bin", seed);
  }
  {  // A second writer on the device while its owner sends, the owner leaving, the second one
     // taking over with its clock restarted.
    Bytes seed;
    const std::vector<msg::ImuReading> a = Move(1, t0, 100, 0.6);
    AppendBatches("headset-0", 0, a, 20, &seed);
    AppendFrame(Flags(false, 1), 1, ImuPayload("headset-0", Reading(1, t0 / 2, 0, 0, kG, 0)),
                &seed);
    AppendFrame(Flags(false, 0, kFrameWriterLeaves), 1,
                ImuPayload("headset-0", Reading(61, t0 + 600'000'000, 0, 0, kG, 0)), &seed);
    AppendBatches("headset-0", 1, Move(1, t0 / 2, 100, 0.4), 20, &seed);
    ok &= Write(dir / "writer_takeover.bin", seed);
  }
  {  // More devices than the service holds (4 here), an empty id, one longer than the IDL's 15.
    Bytes seed;
    const char* ids[] = {"a", "b", "c", "", "d", "e", "device-id-longer-than-fifteen"};
    std::uint64_t seq = 1;
    for (const char* id : ids) {
      AppendFrame(Flags(false, seq % 4), 1, ImuPayload(id, Reading(seq, t0, 0, 0, kG, 0)), &seed);
      ++seq;
    }
    ok &= Write(dir / "many_devices.bin", seed);
  }
  {  // Sequence gaps, a repeat, time going back, a duplicate time, NaN, infinity, out of range,
     // the lowest int64 time, a 2^64 - 1 seq wrapping to 0.
    Bytes seed;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const msg::ImuReading readings[] = {
        Reading(10, t0, 0, 0, kG, 0),
        Reading(15, t0 + 5'000'000, 0, 0, kG, 0),
        Reading(15, t0 + 10'000'000, 0, 0, kG, 0),
        Reading(16, t0 - 1'000'000'000, 0, 0, kG, 0),
        Reading(17, t0 + 5'000'000, 0, 0, kG, 0),
        Reading(18, t0 + 20'000'000, nan, 0, kG, 0),
        Reading(19, t0 + 25'000'000, 0, inf, kG, 0),
        Reading(20, t0 + 30'000'000, 1e6, 0, kG, 0),
        Reading(21, std::numeric_limits<std::int64_t>::min(), 0, 0, kG, 0),
        Reading(std::numeric_limits<std::uint64_t>::max(), t0 + 40'000'000, 0, 0, kG, 0),
        Reading(0, t0 + 45'000'000, 0, 0, kG, 0),
        Reading(1, std::numeric_limits<std::int64_t>::max(), 0, 0, kG, 0),
    };
    for (const msg::ImuReading& r : readings) {
      AppendFrame(Flags(false, 2), 1, ImuPayload("gaps", r), &seed);
    }
    ok &= Write(dir / "awkward_readings.bin", seed);
  }
  {  // The worker busy while three devices send full batches: the queue (128 here) overflows
     // and shares itself out.
    Bytes seed;
    for (int round = 0; round < 2; ++round) {
      for (const char* id : {"x", "y", "z"}) {
        const std::vector<msg::ImuReading> part =
            Move(1 + 64 * round, t0 + round * 640'000'000, 100, 0.64);
        AppendFrame(Flags(true, 3, kFrameWorkerBusy), 1, BatchPayload(id, part), &seed);
      }
    }
    ok &= Write(dir / "queue_overflow.bin", seed);
  }
  {  // A device falls silent: stale after 2 s, released after 30 s, then back.
    Bytes seed;
    AppendFrame(Flags(false, 0), 1, ImuPayload("sleepy", Reading(1, t0, 0, 0, kG, 0)), &seed);
    AppendFrame(Flags(false, 1), 50, ImuPayload("other", Reading(1, t0, 0, 0, kG, 0)), &seed);
    AppendFrame(Flags(false, 1), 200, ImuPayload("other", Reading(2, t0 + 1, 0, 0, kG, 0)), &seed);
    AppendFrame(Flags(false, 0), 1, ImuPayload("sleepy", Reading(2, t0 + 5, 0, 0, kG, 0)), &seed);
    ok &= Write(dir / "stale_release.bin", seed);
  }
  {  // A batch longer than the IDL's 64 (the listener takes it 64 at a time) and an empty one.
    Bytes seed;
    AppendFrame(Flags(true, 0), 1, BatchPayload("long", Move(1, t0, 100, 1.0)), &seed);
    AppendFrame(Flags(true, 0), 1, BatchPayload("long", {}), &seed);
    ok &= Write(dir / "batch_over_bound.bin", seed);
  }
  return ok;
}
#else
bool WriteIdlSeeds(const std::filesystem::path& /*dir*/) { return true; }  // no IDL types
#endif

// A dictionary entry: the token in double quotes, with \\, \" and non-printable bytes escaped.
std::string Entry(const std::string& token) {
  std::string out = "\"";
  for (const char c : token) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u >= 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

bool WriteConfigDictionary(const std::filesystem::path& path) {
  std::set<std::string> tokens = {
      ": ",    "\n",     "\n  ",   "  ",           "# ",          "---\n", "...\n",
      "~",     "null",   "true",   "false",        ".inf",        "-.inf", ".nan",
      "1e308", "1e-320", "-0.0",   "0x10",         "0o17",        "1_000", "[",
      "]",     "{",      "}",      ", ",           "- ",          "&a ",   "*a",
      "<<: ",  "!!str ", "!!int ", "!!float ",     "!",           "'",     "\"",
      "|\n",   ">\n",    "\t",     "\xEF\xBB\xBF", "%YAML 1.2\n", "? "};
  for (const config::KeySpec& spec : config::Spec()) {
    const std::size_t dot = spec.key.find('.');
    tokens.insert(spec.key);
    tokens.insert(spec.key.substr(0, dot));
    tokens.insert(spec.key.substr(dot + 1));
    tokens.insert(spec.default_value);
    for (const std::string& choice : spec.choices) tokens.insert(choice);
    for (const auto& bound : {spec.min, spec.max}) {
      if (bound) tokens.insert(std::to_string(bound->value));
    }
  }
  std::ofstream out(path, std::ios::trunc);
  out << "# imupos_fuzz_config: written by fuzz_prepare from config::Spec()\n";
  for (const std::string& token : tokens) {
    if (!token.empty()) out << Entry(token) << "\n";
  }
  return static_cast<bool>(out);
}

}  // namespace
}  // namespace imupos::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  const bool ok = imupos::fuzz::WriteIdlSeeds(out / "idl") &&
                  imupos::fuzz::WriteConfigDictionary(out / "config.dict");
  if (!ok) {
    std::fprintf(stderr, "fuzz_prepare: cannot write into %s\n", argv[1]);
    return 1;
  }
  return 0;
}
