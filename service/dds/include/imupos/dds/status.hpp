// The service's status as plain C++ values: what imupos/status carries (msg::ServiceStatus and
// msg::DeviceStatus, idl/imupos.idl; docs/topics.md says what each counter means). The service
// fills these and convert.hpp turns them into the message and back, so that a client (a status
// viewer, a health check) reads the same values without touching the generated types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "imupos/core/types.hpp"

namespace imupos::dds {

// The IDL bound of ServiceStatus::devices (sequence<DeviceStatus, 1024>).
constexpr std::size_t kMaxStatusDevices = 1024;

// What a device's stream of readings showed before the estimator, from its sequence numbers and
// writers.
struct StreamCounters {
  std::uint64_t seq_gaps = 0;          // jumps forward in seq (events)
  std::uint64_t seq_missing = 0;       // readings those jumps skipped
  std::uint64_t seq_out_of_order = 0;  // seq not above the last one of the same writer
  std::uint64_t writer_changes = 0;    // a new writer took over the device (publisher restart)
  std::uint64_t resets = 0;  // ... with its clock not after the last accepted reading: the
                             // estimator started over
  // Readings of a second writer while the owner was sending: refused (service.writer_takeover_s).
  std::uint64_t foreign_readings = 0;
  // Readings of this device dropped by the service's own hand-over queue (also in seq_missing).
  std::uint64_t queue_dropped = 0;
};

// One device held by the service. Counts since the device was first seen.
struct DeviceStatus {
  std::string device_id;           // at most kMaxDeviceIdLength characters: no allocation
  bool stale = false;              // silent for longer than service.stale_after_s
  double last_sample_age_s = 0.0;  // service-clock time since its last reading arrived
  std::int64_t last_t_ns = 0;      // device time of that reading
  // What the estimator counted: received, accepted, rejected by reason, time gaps and
  // re-alignments (over every estimator the device had: resets included).
  core::SampleCounters samples;
  StreamCounters stream;
  std::uint64_t poses_published = 0;
  bool restored = false;  // resumed from a state saved by a previous run (service.state_dir)
  // Readings between that state and the first one after the restart (sent while down).
  std::uint64_t outage_readings = 0;
};

// One stage of the worker's latency split, over one status period (seconds).
struct StageTiming {
  double mean_s = 0.0;
  double p99_s = 0.0;  // to within 25 % (the upper edge of a bucket a quarter octave wide)
  double max_s = 0.0;
};

// Where the worker's time went in the last status period (imupos/status TimingSplit).
struct TimingSplit {
  double period_s = 0.0;
  std::uint64_t readings = 0;
  StageTiming dds_in;     // source timestamp to the listener (wall clocks)
  StageTiming queue;      // listener to the worker's pop
  StageTiming estimator;  // the Step
  StageTiming dds_out;    // outputs converted and written
  double write_max_s = 0.0;
  std::string write_max_topic;  // at most 31 characters
  double pass_max_s = 0.0;      // longest time away from the queue
};

// The whole service. Totals cover every device ever seen, released ones included.
struct ServiceStatus {
  std::string service_id;
  std::int64_t stamp_ns = 0;  // wall clock (UTC) when published
  double uptime_s = 0.0;
  std::uint32_t max_devices = 0;
  std::uint32_t devices_active = 0;
  std::uint32_t devices_stale = 0;
  std::uint64_t devices_created = 0;
  std::uint64_t devices_released = 0;
  std::uint64_t devices_evicted = 0;  // on probation and silent, for a newcomer (slots all held)
  std::uint64_t devices_refused = 0;  // distinct ids refused (max_devices reached)
  std::uint64_t samples_refused = 0;  // readings of refused devices
  std::uint64_t samples_bad_device_id = 0;
  std::uint64_t messages_malformed = 0;  // input messages that did not deserialize
  std::uint64_t samples_queue_overflow = 0;
  std::uint64_t samples_queue_share_dropped = 0;  // of it: a device over its fair share
  std::uint32_t queue_capacity = 0;
  std::uint32_t queue_high_water = 0;
  std::uint64_t dds_samples_lost = 0;      // SampleLostStatus of the input readers
  std::uint64_t dds_samples_rejected = 0;  // SampleRejectedStatus of the input readers
  std::uint64_t received_total = 0;
  std::uint64_t accepted_total = 0;
  std::uint64_t rejected_total = 0;
  std::uint64_t seq_missing_total = 0;
  std::uint64_t poses_published_total = 0;
  std::uint64_t publish_errors = 0;
  std::uint64_t devices_restored = 0;       // resumed from a saved state
  std::uint64_t state_restore_refused = 0;  // saved states not used (logged with the reason)
  std::uint64_t state_saves = 0;
  std::uint64_t state_save_errors = 0;
  // sensor_msgs/Imu messages refused before the queue (ros2.enabled), by reason.
  std::uint64_t ros2_rejected_bad_stamp = 0;
  std::uint64_t ros2_rejected_no_gyro = 0;
  std::uint64_t ros2_rejected_no_accel = 0;
  // security.bind_device_ids: readings refused because their device_id is not one their
  // writer's partitions device/<id> name, or their writer is unknown to discovery.
  std::uint64_t readings_refused_not_partition = 0;
  std::uint64_t readings_refused_unknown_writer = 0;
  TimingSplit timing;                 // the worker's last status period
  std::vector<DeviceStatus> devices;  // every device held, by device_id; at most kMaxStatusDevices
  // fleet.enabled (docs/scaling.md): members counted alive (0 when off), buckets owned, changes
  // of the share, devices begun because a change gave their bucket, devices let go when one took
  // it.
  std::uint32_t fleet_members = 0;
  std::uint32_t fleet_buckets_owned = 0;
  std::uint64_t fleet_membership_changes = 0;
  std::uint64_t fleet_devices_adopted = 0;
  std::uint64_t fleet_devices_handed_off = 0;
  // service.step_on_receive: readings stepped on the receive thread instead of queued.
  std::uint64_t samples_stepped_on_receive = 0;
};

}  // namespace imupos::dds
