#include "metrics.hpp"

#include <prometheus/collectable.h>
#include <prometheus/exposer.h>
#include <prometheus/metric_family.h>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "imupos/core/types.hpp"

namespace imupos::runtime {
namespace {

using prometheus::ClientMetric;
using prometheus::MetricFamily;
using prometheus::MetricType;

MetricFamily Family(const std::string& name, const char* help, MetricType type) {
  MetricFamily family;
  family.name = name;
  family.help = help;
  family.type = type;
  return family;
}

// One sample of family, with labels.
void Add(MetricFamily* family, double value, std::vector<ClientMetric::Label> labels = {}) {
  ClientMetric metric;
  metric.label = std::move(labels);
  if (family->type == MetricType::Counter) {
    metric.counter.value = value;
  } else {
    metric.gauge.value = value;
  }
  family->metric.push_back(std::move(metric));
}

MetricFamily One(const std::string& name, const char* help, MetricType type, double value) {
  MetricFamily family = Family(name, help, type);
  Add(&family, value);
  return family;
}

}  // namespace

class MetricsExporter::Collector : public prometheus::Collectable {
 public:
  explicit Collector(const SampleQueue* queue) : queue_(queue) {}

  bool Offer(const dds::ServiceStatus& status, const WorkerLatency& latency) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      skipped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    status_ = status;
    latency_ = latency;
    have_status_ = true;
    return true;
  }

  std::vector<MetricFamily> Collect() const override {
    std::vector<MetricFamily> out;
    const auto C = MetricType::Counter;
    const auto G = MetricType::Gauge;
    out.push_back(One("imupos_queue_depth", "Readings waiting in the hand-over queue now", G,
                      static_cast<double>(queue_->size())));
    out.push_back(One("imupos_metrics_snapshots_skipped_total",
                      "Status copies the worker skipped because a scrape held the last one", C,
                      static_cast<double>(skipped_.load(std::memory_order_relaxed))));
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_status_) return out;
    const dds::ServiceStatus& s = status_;
    const std::pair<const char*, double> service_counters[] = {
        {"devices_created", static_cast<double>(s.devices_created)},
        {"devices_released", static_cast<double>(s.devices_released)},
        {"devices_evicted", static_cast<double>(s.devices_evicted)},
        {"devices_refused", static_cast<double>(s.devices_refused)},
        {"samples_refused", static_cast<double>(s.samples_refused)},
        {"samples_bad_device_id", static_cast<double>(s.samples_bad_device_id)},
        {"messages_malformed", static_cast<double>(s.messages_malformed)},
        {"samples_queue_overflow", static_cast<double>(s.samples_queue_overflow)},
        {"samples_queue_share_dropped", static_cast<double>(s.samples_queue_share_dropped)},
        {"samples_stepped_on_receive", static_cast<double>(s.samples_stepped_on_receive)},
        {"dds_samples_lost", static_cast<double>(s.dds_samples_lost)},
        {"dds_samples_rejected", static_cast<double>(s.dds_samples_rejected)},
        {"received", static_cast<double>(s.received_total)},
        {"accepted", static_cast<double>(s.accepted_total)},
        {"rejected", static_cast<double>(s.rejected_total)},
        {"seq_missing", static_cast<double>(s.seq_missing_total)},
        {"poses_published", static_cast<double>(s.poses_published_total)},
        {"publish_errors", static_cast<double>(s.publish_errors)},
        {"devices_restored", static_cast<double>(s.devices_restored)},
        {"state_restore_refused", static_cast<double>(s.state_restore_refused)},
        {"state_saves", static_cast<double>(s.state_saves)},
        {"state_save_errors", static_cast<double>(s.state_save_errors)},
        {"ros2_rejected_bad_stamp", static_cast<double>(s.ros2_rejected_bad_stamp)},
        {"ros2_rejected_no_gyro", static_cast<double>(s.ros2_rejected_no_gyro)},
        {"ros2_rejected_no_accel", static_cast<double>(s.ros2_rejected_no_accel)},
        {"readings_refused_not_partition", static_cast<double>(s.readings_refused_not_partition)},
        {"readings_refused_unknown_writer", static_cast<double>(s.readings_refused_unknown_writer)},
    };
    for (const auto& [name, value] : service_counters) {
      out.push_back(One(std::string("imupos_") + name + "_total",
                        "Service-wide count of the status topic's counter of this name "
                        "(docs/topics.md), as of the last status",
                        C, value));
    }
    out.push_back(One("imupos_devices_active", "Devices held, as of the last status", G,
                      static_cast<double>(s.devices_active)));
    out.push_back(One("imupos_devices_stale", "Devices held but silent (service.stale_after_s)", G,
                      static_cast<double>(s.devices_stale)));
    out.push_back(
        One("imupos_max_devices", "service.max_devices", G, static_cast<double>(s.max_devices)));
    out.push_back(One("imupos_queue_capacity", "Entries of the hand-over queue", G,
                      static_cast<double>(s.queue_capacity)));
    out.push_back(One("imupos_queue_high_water", "Most entries ever waiting in the queue", G,
                      static_cast<double>(s.queue_high_water)));
    out.push_back(One("imupos_uptime_seconds",
                      "Time since the service started, as of the last "
                      "status",
                      G, s.uptime_s));
    out.push_back(One("imupos_status_stamp_seconds",
                      "Wall-clock time (UTC, s since 1970) of the last status", G,
                      static_cast<double>(s.stamp_ns) * 1e-9));
    AddDevices(s, &out);
    AddLatency(&out);
    AddTiming(s.timing, &out);
    return out;
  }

 private:
  static void AddDevices(const dds::ServiceStatus& s, std::vector<MetricFamily>* out) {
    const auto C = MetricType::Counter;
    MetricFamily received =
        Family("imupos_device_received_total", "Readings of the device handed to its estimator", C);
    MetricFamily accepted =
        Family("imupos_device_accepted_total", "Readings of the device accepted", C);
    MetricFamily rejected = Family("imupos_device_rejected_total",
                                   "Readings of the device rejected, by reason (label reason)", C);
    MetricFamily seq_missing = Family("imupos_device_seq_missing_total",
                                      "Readings of the device missing by sequence number", C);
    MetricFamily queue_dropped = Family("imupos_device_queue_dropped_total",
                                        "Readings of the device the hand-over queue dropped", C);
    MetricFamily foreign = Family("imupos_device_foreign_readings_total",
                                  "Readings of a second writer refused while the owner sends", C);
    MetricFamily resets =
        Family("imupos_device_resets_total", "Times the device's estimator started over", C);
    MetricFamily poses = Family("imupos_device_poses_published_total", "Poses published", C);
    MetricFamily stale = Family("imupos_device_stale",
                                "1 when the device is silent (stale), else 0", MetricType::Gauge);
    MetricFamily age = Family("imupos_device_last_sample_age_seconds",
                              "Time since the device's last reading arrived", MetricType::Gauge);
    using core::SampleVerdict;
    const std::pair<const char*, SampleVerdict> reasons[] = {
        {"non_finite", SampleVerdict::kNonFinite},
        {"out_of_range", SampleVerdict::kOutOfRange},
        {"time_backwards", SampleVerdict::kTimeBackwards},
        {"duplicate", SampleVerdict::kDuplicate}};
    for (const dds::DeviceStatus& d : s.devices) {
      const ClientMetric::Label device{"device", d.device_id};
      Add(&received, static_cast<double>(d.samples.received), {device});
      Add(&accepted, static_cast<double>(d.samples.accepted), {device});
      for (const auto& [reason, verdict] : reasons) {
        Add(&rejected, static_cast<double>(d.samples.rejected[static_cast<std::size_t>(verdict)]),
            {device, {"reason", reason}});
      }
      Add(&seq_missing, static_cast<double>(d.stream.seq_missing), {device});
      Add(&queue_dropped, static_cast<double>(d.stream.queue_dropped), {device});
      Add(&foreign, static_cast<double>(d.stream.foreign_readings), {device});
      Add(&resets, static_cast<double>(d.stream.resets), {device});
      Add(&poses, static_cast<double>(d.poses_published), {device});
      Add(&stale, d.stale ? 1.0 : 0.0, {device});
      Add(&age, d.last_sample_age_s, {device});
    }
    for (MetricFamily* f : {&received, &accepted, &rejected, &seq_missing, &queue_dropped, &foreign,
                            &resets, &poses, &stale, &age}) {
      out->push_back(std::move(*f));
    }
  }

  void AddLatency(std::vector<MetricFamily>* out) const {
    MetricFamily family = Family("imupos_worker_latency_seconds",
                                 "Time from a reading's arrival to the end of the worker's "
                                 "processing of it (estimator and outputs), as of the last status",
                                 MetricType::Histogram);
    ClientMetric metric;
    std::uint64_t cumulative = 0;
    for (std::size_t i = 0; i < latency_.counts.size(); ++i) {
      cumulative += latency_.counts[i];
      ClientMetric::Bucket bucket;
      bucket.cumulative_count = cumulative;
      bucket.upper_bound = i < WorkerLatency::kBounds_s.size()
                               ? WorkerLatency::kBounds_s[i]
                               : std::numeric_limits<double>::infinity();
      metric.histogram.bucket.push_back(bucket);
    }
    metric.histogram.sample_count = latency_.count;
    metric.histogram.sample_sum = latency_.sum_s;
    family.metric.push_back(std::move(metric));
    out->push_back(std::move(family));
  }

  // The status's TimingSplit (the last status period) as gauges.
  static void AddTiming(const dds::TimingSplit& t, std::vector<MetricFamily>* out) {
    const auto G = MetricType::Gauge;
    MetricFamily stages = Family("imupos_worker_stage_seconds",
                                 "A reading's time in each stage (label stage: dds_in, queue, "
                                 "estimator, dds_out; label stat: mean, p99, max) over the last "
                                 "status period",
                                 G);
    const std::pair<const char*, const dds::StageTiming*> split[] = {{"dds_in", &t.dds_in},
                                                                     {"queue", &t.queue},
                                                                     {"estimator", &t.estimator},
                                                                     {"dds_out", &t.dds_out}};
    for (const auto& [name, stage] : split) {
      Add(&stages, stage->mean_s, {{"stage", name}, {"stat", "mean"}});
      Add(&stages, stage->p99_s, {{"stage", name}, {"stat", "p99"}});
      Add(&stages, stage->max_s, {{"stage", name}, {"stat", "max"}});
    }
    out->push_back(std::move(stages));
    out->push_back(One("imupos_worker_write_max_seconds",
                       "The longest DataWriter::write() of the last status period", G,
                       t.write_max_s));
    out->push_back(One("imupos_worker_pass_max_seconds",
                       "The longest time the worker spent away from the queue in the last status "
                       "period",
                       G, t.pass_max_s));
  }

  const SampleQueue* queue_;
  mutable std::mutex mutex_;  // the worker only ever try_locks it
  dds::ServiceStatus status_;
  WorkerLatency latency_;
  bool have_status_ = false;
  std::atomic<std::uint64_t> skipped_{0};
};

MetricsExporter::MetricsExporter(const std::string& listen, const SampleQueue* queue)
    : collector_(std::make_shared<Collector>(queue)) {
  try {
    // One HTTP thread: scrapes are rare, and the service's cores are for the worker.
    exposer_ = std::make_unique<prometheus::Exposer>(listen, 1);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot listen on " + listen + ": " + e.what());
  }
  exposer_->RegisterCollectable(collector_);
  const std::vector<int> ports = exposer_->GetListeningPorts();
  port_ = ports.empty() ? 0 : ports.front();
}

MetricsExporter::~MetricsExporter() { exposer_.reset(); }

bool MetricsExporter::Offer(const dds::ServiceStatus& status, const WorkerLatency& latency) {
  return collector_->Offer(status, latency);
}

}  // namespace imupos::runtime
