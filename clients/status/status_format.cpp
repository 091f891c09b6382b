#include "status/status_format.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "imupos/core/types.hpp"

namespace imupos::status {
namespace {

using core::SampleVerdict;

std::uint64_t Rejected(const core::SampleCounters& c, SampleVerdict verdict) {
  return c.rejected[static_cast<std::size_t>(verdict)];
}

// Writes "name":value pairs of one JSON object, commas between them.
class JsonObject {
 public:
  explicit JsonObject(std::ostringstream* out) : out_(out) { *out_ << '{'; }
  void Close() { *out_ << '}'; }

  void Field(const char* name, std::uint64_t value) { Name(name) << value; }
  void Field(const char* name, std::uint32_t value) { Name(name) << value; }
  void Field(const char* name, std::int64_t value) { Name(name) << value; }
  void Field(const char* name, bool value) { Name(name) << (value ? "true" : "false"); }
  void Field(const char* name, double value) {
    std::ostream& out = Name(name);
    if (!std::isfinite(value)) {
      out << "null";
      return;
    }
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    out << text;
  }
  void Field(const char* name, const std::string& value) { Name(name) << JsonString(value); }
  // The caller writes the value (an object or an array) right after.
  std::ostream& Raw(const char* name) { return Name(name); }

 private:
  std::ostream& Name(const char* name) {
    if (!first_) *out_ << ',';
    first_ = false;
    *out_ << '"' << name << "\":";
    return *out_;
  }
  std::ostringstream* out_;
  bool first_ = true;
};

void DeviceJson(const dds::DeviceStatus& d, std::ostringstream* out) {
  JsonObject o(out);
  o.Field("device_id", d.device_id);
  o.Field("stale", d.stale);
  o.Field("last_sample_age_s", d.last_sample_age_s);
  o.Field("last_t_ns", d.last_t_ns);
  o.Field("received", d.samples.received);
  o.Field("accepted", d.samples.accepted);
  o.Raw("rejected");
  {
    JsonObject r(out);
    r.Field("total", d.samples.rejected_total());
    r.Field("non_finite", Rejected(d.samples, SampleVerdict::kNonFinite));
    r.Field("out_of_range", Rejected(d.samples, SampleVerdict::kOutOfRange));
    r.Field("time_backwards", Rejected(d.samples, SampleVerdict::kTimeBackwards));
    r.Field("duplicate", Rejected(d.samples, SampleVerdict::kDuplicate));
    r.Close();
  }
  o.Field("time_gaps", d.samples.gaps);
  o.Field("realignments", d.samples.realignments);
  o.Field("motions_lost", d.samples.motions_lost);
  o.Field("seq_gaps", d.stream.seq_gaps);
  o.Field("seq_missing", d.stream.seq_missing);
  o.Field("seq_out_of_order", d.stream.seq_out_of_order);
  o.Field("writer_changes", d.stream.writer_changes);
  o.Field("resets", d.stream.resets);
  o.Field("foreign_readings", d.stream.foreign_readings);
  o.Field("queue_dropped", d.stream.queue_dropped);
  o.Field("poses_published", d.poses_published);
  o.Field("restored", d.restored);
  o.Field("outage_readings", d.outage_readings);
  o.Close();
}

// The service-wide reasons a reading (or a device) was refused or lost before the estimator.
std::vector<std::pair<const char*, std::uint64_t>> ServiceRefusals(const dds::ServiceStatus& s) {
  return {{"devices_refused", s.devices_refused},
          {"samples_refused", s.samples_refused},
          {"samples_bad_device_id", s.samples_bad_device_id},
          {"messages_malformed", s.messages_malformed},
          {"samples_queue_overflow", s.samples_queue_overflow},
          {"samples_queue_share_dropped", s.samples_queue_share_dropped},
          {"dds_samples_lost", s.dds_samples_lost},
          {"dds_samples_rejected", s.dds_samples_rejected},
          {"ros2_rejected_bad_stamp", s.ros2_rejected_bad_stamp},
          {"ros2_rejected_no_gyro", s.ros2_rejected_no_gyro},
          {"ros2_rejected_no_accel", s.ros2_rejected_no_accel},
          {"readings_refused_not_partition", s.readings_refused_not_partition},
          {"readings_refused_unknown_writer", s.readings_refused_unknown_writer},
          {"publish_errors", s.publish_errors},
          {"state_save_errors", s.state_save_errors}};
}

// A device's readings not used, by reason.
std::vector<std::pair<const char*, std::uint64_t>> DeviceRefusals(const dds::DeviceStatus& d) {
  return {{"non_finite", Rejected(d.samples, SampleVerdict::kNonFinite)},
          {"out_of_range", Rejected(d.samples, SampleVerdict::kOutOfRange)},
          {"time_backwards", Rejected(d.samples, SampleVerdict::kTimeBackwards)},
          {"duplicate", Rejected(d.samples, SampleVerdict::kDuplicate)},
          {"foreign", d.stream.foreign_readings},
          {"queue_dropped", d.stream.queue_dropped}};
}

// "name count, name count" of the counts above zero; "none" when there is none.
std::string NonZero(const std::vector<std::pair<const char*, std::uint64_t>>& counts) {
  std::ostringstream out;
  for (const auto& [name, count] : counts) {
    if (count == 0) continue;
    if (out.tellp() > 0) out << ", ";
    out << name << ' ' << count;
  }
  return out.tellp() > 0 ? out.str() : "none";
}

}  // namespace

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", u);
      out += escaped;
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

std::string ToJson(const dds::ServiceStatus& s) {
  std::ostringstream out;
  JsonObject o(&out);
  o.Field("service_id", s.service_id);
  o.Field("stamp_ns", s.stamp_ns);
  o.Field("uptime_s", s.uptime_s);
  o.Field("max_devices", s.max_devices);
  o.Field("devices_active", s.devices_active);
  o.Field("devices_stale", s.devices_stale);
  o.Field("devices_created", s.devices_created);
  o.Field("devices_released", s.devices_released);
  o.Field("devices_evicted", s.devices_evicted);
  o.Field("devices_refused", s.devices_refused);
  o.Field("samples_refused", s.samples_refused);
  o.Field("samples_bad_device_id", s.samples_bad_device_id);
  o.Field("messages_malformed", s.messages_malformed);
  o.Field("samples_queue_overflow", s.samples_queue_overflow);
  o.Field("samples_queue_share_dropped", s.samples_queue_share_dropped);
  o.Field("queue_capacity", s.queue_capacity);
  o.Field("queue_high_water", s.queue_high_water);
  o.Field("dds_samples_lost", s.dds_samples_lost);
  o.Field("dds_samples_rejected", s.dds_samples_rejected);
  o.Field("received_total", s.received_total);
  o.Field("accepted_total", s.accepted_total);
  o.Field("rejected_total", s.rejected_total);
  o.Field("seq_missing_total", s.seq_missing_total);
  o.Field("poses_published_total", s.poses_published_total);
  o.Field("publish_errors", s.publish_errors);
  o.Field("devices_restored", s.devices_restored);
  o.Field("state_restore_refused", s.state_restore_refused);
  o.Field("state_saves", s.state_saves);
  o.Field("state_save_errors", s.state_save_errors);
  o.Field("ros2_rejected_bad_stamp", s.ros2_rejected_bad_stamp);
  o.Field("ros2_rejected_no_gyro", s.ros2_rejected_no_gyro);
  o.Field("ros2_rejected_no_accel", s.ros2_rejected_no_accel);
  o.Field("readings_refused_not_partition", s.readings_refused_not_partition);
  o.Field("readings_refused_unknown_writer", s.readings_refused_unknown_writer);
  o.Raw("timing");
  {
    const dds::TimingSplit& t = s.timing;
    JsonObject j(&out);
    j.Field("period_s", t.period_s);
    j.Field("readings", t.readings);
    const std::pair<const char*, const dds::StageTiming*> stages[] = {{"dds_in", &t.dds_in},
                                                                      {"queue", &t.queue},
                                                                      {"estimator", &t.estimator},
                                                                      {"dds_out", &t.dds_out}};
    for (const auto& [name, stage] : stages) {
      j.Raw(name);
      JsonObject st(&out);
      st.Field("mean_s", stage->mean_s);
      st.Field("p99_s", stage->p99_s);
      st.Field("max_s", stage->max_s);
      st.Close();
    }
    j.Field("write_max_s", t.write_max_s);
    j.Field("write_max_topic", t.write_max_topic);
    j.Field("pass_max_s", t.pass_max_s);
    j.Close();
  }
  o.Field("fleet_members", s.fleet_members);
  o.Field("fleet_buckets_owned", s.fleet_buckets_owned);
  o.Field("fleet_membership_changes", s.fleet_membership_changes);
  o.Field("fleet_devices_adopted", s.fleet_devices_adopted);
  o.Field("fleet_devices_handed_off", s.fleet_devices_handed_off);
  o.Field("samples_stepped_on_receive", s.samples_stepped_on_receive);
  o.Raw("devices") << '[';
  for (std::size_t i = 0; i < s.devices.size(); ++i) {
    if (i > 0) out << ',';
    DeviceJson(s.devices[i], &out);
  }
  out << ']';
  o.Close();
  return out.str();
}

std::string ToTable(const dds::ServiceStatus& s) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line,
                "service %s, up %.1f s: %u of %u devices active (%u stale), %llu created, %llu "
                "released, %llu evicted; queue high water %u of %u\n",
                s.service_id.c_str(), s.uptime_s, s.devices_active, s.max_devices, s.devices_stale,
                static_cast<unsigned long long>(s.devices_created),
                static_cast<unsigned long long>(s.devices_released),
                static_cast<unsigned long long>(s.devices_evicted), s.queue_high_water,
                s.queue_capacity);
  out << line;
  std::snprintf(line, sizeof line,
                "readings: %llu received, %llu accepted, %llu rejected, %llu missing (seq); %llu "
                "poses published\n",
                static_cast<unsigned long long>(s.received_total),
                static_cast<unsigned long long>(s.accepted_total),
                static_cast<unsigned long long>(s.rejected_total),
                static_cast<unsigned long long>(s.seq_missing_total),
                static_cast<unsigned long long>(s.poses_published_total));
  out << line;
  out << "refused or lost: " << NonZero(ServiceRefusals(s)) << '\n';
  {
    const dds::TimingSplit& t = s.timing;
    std::snprintf(
        line, sizeof line,
        "worker, last %.1f s, %llu readings, p99/max ms: dds in %.3f/%.3f, queue "
        "%.3f/%.3f, estimator %.3f/%.3f, dds out %.3f/%.3f; longest write %.3f ms "
        "(%s), longest pass %.3f ms\n",
        t.period_s, static_cast<unsigned long long>(t.readings), t.dds_in.p99_s * 1e3,
        t.dds_in.max_s * 1e3, t.queue.p99_s * 1e3, t.queue.max_s * 1e3, t.estimator.p99_s * 1e3,
        t.estimator.max_s * 1e3, t.dds_out.p99_s * 1e3, t.dds_out.max_s * 1e3, t.write_max_s * 1e3,
        t.write_max_topic.empty() ? "none" : t.write_max_topic.c_str(), t.pass_max_s * 1e3);
    out << line;
  }
  std::snprintf(line, sizeof line, "%-15s %-5s %9s %10s %10s %9s %8s %10s  %s\n", "device", "stale",
                "last (s)", "received", "accepted", "rejected", "missing", "poses", "refusals");
  out << line;
  for (const dds::DeviceStatus& d : s.devices) {
    std::snprintf(line, sizeof line, "%-15s %-5s %9.3f %10llu %10llu %9llu %8llu %10llu  %s\n",
                  d.device_id.c_str(), d.stale ? "yes" : "no", d.last_sample_age_s,
                  static_cast<unsigned long long>(d.samples.received),
                  static_cast<unsigned long long>(d.samples.accepted),
                  static_cast<unsigned long long>(d.samples.rejected_total()),
                  static_cast<unsigned long long>(d.stream.seq_missing),
                  static_cast<unsigned long long>(d.poses_published),
                  NonZero(DeviceRefusals(d)).c_str());
    out << line;
  }
  if (s.devices.empty()) out << "(no device)\n";
  return out.str();
}

}  // namespace imupos::status
