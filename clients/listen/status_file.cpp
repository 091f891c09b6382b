#include "listen/status_file.hpp"

#include <sstream>

#include "imupos/dds/convert.hpp"

namespace imupos::listen {

std::string StatusTsv(const Store& store, std::uint64_t pose_samples_lost) {
  std::ostringstream out;
  auto line = [&out](const std::string& name, auto value) { out << name << '\t' << value << '\n'; };
  line("statuses_received", store.statuses);
  if (store.statuses > 0) {
    const dds::ServiceStatus s = dds::FromMsg(store.status);
    line("service_id", s.service_id);
    line("uptime_s", s.uptime_s);
    line("devices_active", s.devices_active);
    line("devices_stale", s.devices_stale);
    line("devices_created", s.devices_created);
    line("devices_released", s.devices_released);
    line("devices_evicted", s.devices_evicted);
    line("devices_refused", s.devices_refused);
    line("samples_refused", s.samples_refused);
    line("samples_bad_device_id", s.samples_bad_device_id);
    line("messages_malformed", s.messages_malformed);
    line("samples_queue_overflow", s.samples_queue_overflow);
    line("samples_queue_share_dropped", s.samples_queue_share_dropped);
    line("queue_capacity", s.queue_capacity);
    line("queue_high_water", s.queue_high_water);
    line("dds_samples_lost", s.dds_samples_lost);
    line("dds_samples_rejected", s.dds_samples_rejected);
    line("received_total", s.received_total);
    line("accepted_total", s.accepted_total);
    line("rejected_total", s.rejected_total);
    line("seq_missing_total", s.seq_missing_total);
    line("poses_published_total", s.poses_published_total);
    line("publish_errors", s.publish_errors);
    line("timing.period_s", s.timing.period_s);
    line("timing.readings", s.timing.readings);
    for (const auto& [name, stage] :
         {std::pair<const char*, const dds::StageTiming*>{"dds_in", &s.timing.dds_in},
          {"queue", &s.timing.queue},
          {"estimator", &s.timing.estimator},
          {"dds_out", &s.timing.dds_out}}) {
      const std::string p = std::string("timing.") + name + ".";
      line(p + "mean_s", stage->mean_s);
      line(p + "p99_s", stage->p99_s);
      line(p + "max_s", stage->max_s);
    }
    line("timing.write_max_s", s.timing.write_max_s);
    line("timing.write_max_topic", s.timing.write_max_topic);
    line("timing.pass_max_s", s.timing.pass_max_s);
    for (const dds::DeviceStatus& d : s.devices) {
      const std::string p = "device." + d.device_id + ".";
      line(p + "received", d.samples.received);
      line(p + "accepted", d.samples.accepted);
      line(p + "rejected", d.samples.rejected_total());
      line(p + "seq_missing", d.stream.seq_missing);
      line(p + "queue_dropped", d.stream.queue_dropped);
      line(p + "motions_lost", d.samples.motions_lost);
      line(p + "writer_changes", d.stream.writer_changes);
      line(p + "resets", d.stream.resets);
      line(p + "poses_published", d.poses_published);
    }
  }
  line("listen.pose_samples_lost", pose_samples_lost);
  for (const auto& [id, d] : store.devices) line("listen.poses." + id, d.poses);
  return out.str();
}

}  // namespace imupos::listen
