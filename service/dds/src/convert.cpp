#include "imupos/dds/convert.hpp"

#include <algorithm>

namespace imupos::dds {
namespace {

void ToMsg(const Eigen::Vector3d& v, msg::Vector3* out) {
  out->x(v.x());
  out->y(v.y());
  out->z(v.z());
}

Eigen::Vector3d ToCore(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

void ToMsg(const Eigen::Quaterniond& q, msg::Quaternion* out) {
  out->w(q.w());
  out->x(q.x());
  out->y(q.y());
  out->z(q.z());
}

// Eigen's (w, x, y, z) constructor: the storage order inside Eigen is x, y, z, w.
Eigen::Quaterniond ToCore(const msg::Quaternion& q) { return {q.w(), q.x(), q.y(), q.z()}; }

std::uint64_t& Rejected(core::SampleCounters& counters, core::SampleVerdict verdict) {
  return counters.rejected[static_cast<std::size_t>(verdict)];
}

std::uint64_t Rejected(const core::SampleCounters& counters, core::SampleVerdict verdict) {
  return counters.rejected[static_cast<std::size_t>(verdict)];
}

}  // namespace

core::ImuSample ToCore(const msg::ImuReading& reading) {
  core::ImuSample sample;
  sample.t_ns = reading.t_ns();
  sample.accel_m_s2 = ToCore(reading.accel_m_s2());
  sample.gyro_rad_s = ToCore(reading.gyro_rad_s());
  return sample;
}

void ToMsg(const core::ImuSample& sample, std::uint64_t seq, msg::ImuReading* out) {
  out->seq(seq);
  out->t_ns(sample.t_ns);
  ToMsg(sample.accel_m_s2, &out->accel_m_s2());
  ToMsg(sample.gyro_rad_s, &out->gyro_rad_s());
  out->has_temperature(false);
  out->temperature_c(0.0f);
}

msg::MotionState ToMsg(core::MotionState state) {
  switch (state) {
    case core::MotionState::kUnaligned:
      return msg::MOTION_UNALIGNED;
    case core::MotionState::kStill:
      return msg::MOTION_STILL;
    case core::MotionState::kMoving:
      return msg::MOTION_MOVING;
  }
  return msg::MOTION_UNALIGNED;
}

core::MotionState ToCore(msg::MotionState state) {
  switch (state) {
    case msg::MOTION_UNALIGNED:
      return core::MotionState::kUnaligned;
    case msg::MOTION_STILL:
      return core::MotionState::kStill;
    case msg::MOTION_MOVING:
      return core::MotionState::kMoving;
  }
  return core::MotionState::kUnaligned;
}

void ToMsg(const core::PoseEstimate& pose, std::uint64_t source_seq, msg::Pose* out) {
  out->source_seq(source_seq);
  out->t_ns(pose.t_ns);
  out->valid(pose.valid);
  out->frame(kPoseFrame);
  ToMsg(pose.p_nav_m, &out->p_nav_m());
  ToMsg(pose.v_nav_m_s, &out->v_nav_m_s());
  ToMsg(pose.q_nav_body, &out->q_nav_body());
  out->still(pose.still);
  out->time_since_zupt_s(pose.time_since_zupt_s);
  ToMsg(pose.w_body_rad_s, &out->w_body_rad_s());
  ToMsg(pose.covariance.p_var_nav_m2, &out->p_var_nav_m2());
  ToMsg(pose.covariance.v_var_nav_m2_s2, &out->v_var_nav_m2_s2());
  ToMsg(pose.covariance.att_var_nav_rad2, &out->att_var_nav_rad2());
}

core::PoseEstimate ToCore(const msg::Pose& pose) {
  core::PoseEstimate out;
  out.t_ns = pose.t_ns();
  out.valid = pose.valid();
  out.p_nav_m = ToCore(pose.p_nav_m());
  out.v_nav_m_s = ToCore(pose.v_nav_m_s());
  out.q_nav_body = ToCore(pose.q_nav_body());
  out.still = pose.still();
  out.time_since_zupt_s = pose.time_since_zupt_s();
  out.w_body_rad_s = ToCore(pose.w_body_rad_s());
  out.covariance.p_var_nav_m2 = ToCore(pose.p_var_nav_m2());
  out.covariance.v_var_nav_m2_s2 = ToCore(pose.v_var_nav_m2_s2());
  out.covariance.att_var_nav_rad2 = ToCore(pose.att_var_nav_rad2());
  return out;
}

void ToMsg(const core::BiasEstimate& bias, std::uint64_t source_seq, std::int64_t t_ns,
           msg::Bias* out) {
  out->source_seq(source_seq);
  out->t_ns(t_ns);
  out->estimate_seq(bias.sequence);
  out->valid(bias.valid);
  out->accepted(bias.accepted);
  out->reject_reason(bias.reject_reason != nullptr ? bias.reject_reason : "");
  ToMsg(bias.accel_nav_m_s2, &out->accel_nav_m_s2());
  ToMsg(bias.gyro_body_rad_s, &out->gyro_body_rad_s());
  ToMsg(bias.accel_spread_m_s2, &out->accel_spread_m_s2());
  ToMsg(bias.gyro_spread_rad_s, &out->gyro_spread_rad_s());
  out->gravity_m_s2(bias.gravity_m_s2);
  out->sample_count(bias.sample_count);
  out->window_start_ns(bias.window_start_ns);
  out->window_end_ns(bias.window_end_ns);
  out->frozen(bias.frozen);
}

core::BiasEstimate ToCore(const msg::Bias& bias) {
  core::BiasEstimate out;
  out.valid = bias.valid();
  out.accepted = bias.accepted();
  out.reject_reason = bias.reject_reason().c_str();
  out.accel_nav_m_s2 = ToCore(bias.accel_nav_m_s2());
  out.gyro_body_rad_s = ToCore(bias.gyro_body_rad_s());
  out.accel_spread_m_s2 = ToCore(bias.accel_spread_m_s2());
  out.gyro_spread_rad_s = ToCore(bias.gyro_spread_rad_s());
  out.gravity_m_s2 = bias.gravity_m_s2();
  out.sample_count = bias.sample_count();
  out.window_start_ns = bias.window_start_ns();
  out.window_end_ns = bias.window_end_ns();
  out.sequence = bias.estimate_seq();
  out.frozen = bias.frozen();
  return out;
}

const char* ToString(CommandKind kind) {
  switch (kind) {
    case CommandKind::kRecenter:
      return "recenter";
    case CommandKind::kReset:
      return "reset";
    case CommandKind::kFreezeBias:
      return "freeze-bias";
    case CommandKind::kUnfreezeBias:
      return "unfreeze-bias";
    case CommandKind::kSeedGyroBias:
      return "seed-gyro-bias";
    case CommandKind::kUnknown:
      break;
  }
  return "unknown";
}

CommandRequest ToCore(const msg::Command& command) {
  CommandRequest out;
  out.id = command.command_id();
  switch (command.kind()) {
    case msg::COMMAND_RECENTER:
      out.kind = CommandKind::kRecenter;
      break;
    case msg::COMMAND_RESET:
      out.kind = CommandKind::kReset;
      break;
    case msg::COMMAND_FREEZE_BIAS:
      out.kind = CommandKind::kFreezeBias;
      break;
    case msg::COMMAND_UNFREEZE_BIAS:
      out.kind = CommandKind::kUnfreezeBias;
      break;
    case msg::COMMAND_SEED_GYRO_BIAS:
      out.kind = CommandKind::kSeedGyroBias;
      break;
    default:  // an enum value from outside the IDL's (CDR carries any 32-bit value)
      out.kind = CommandKind::kUnknown;
      break;
  }
  out.gyro_bias_body_rad_s = ToCore(command.gyro_bias_body_rad_s());
  out.gyro_bias_sigma_rad_s = command.gyro_bias_sigma_rad_s();
  return out;
}

void ToMsg(const core::StillnessInfo& stillness, std::uint64_t source_seq, std::int64_t t_ns,
           msg::Stillness* out) {
  out->source_seq(source_seq);
  out->t_ns(t_ns);
  out->state(ToMsg(stillness.state));
  out->still(stillness.still);
  out->statistic(stillness.statistic);
  out->threshold(stillness.threshold);
  out->time_in_state_s(stillness.time_in_state_s);
  out->transitions(stillness.transitions);
  out->implausible_tilt_drifts(stillness.implausible_tilt_drifts);
  out->level_floor_stops(stillness.level_floor_stops);
  out->threshold_raised(stillness.threshold_raised);
}

core::StillnessInfo ToCore(const msg::Stillness& stillness) {
  core::StillnessInfo out;
  out.state = ToCore(stillness.state());
  out.still = stillness.still();
  out.statistic = stillness.statistic();
  out.threshold = stillness.threshold();
  out.time_in_state_s = stillness.time_in_state_s();
  out.transitions = stillness.transitions();
  out.implausible_tilt_drifts = stillness.implausible_tilt_drifts();
  out.level_floor_stops = stillness.level_floor_stops();
  out.threshold_raised = stillness.threshold_raised();
  return out;
}

void ToMsg(const DeviceStatus& status, msg::DeviceStatus* out) {
  out->device_id(status.device_id);
  out->stale(status.stale);
  out->last_sample_age_s(status.last_sample_age_s);
  out->last_t_ns(status.last_t_ns);
  const core::SampleCounters& c = status.samples;
  out->received(c.received);
  out->accepted(c.accepted);
  out->rejected_non_finite(Rejected(c, core::SampleVerdict::kNonFinite));
  out->rejected_out_of_range(Rejected(c, core::SampleVerdict::kOutOfRange));
  out->rejected_time_backwards(Rejected(c, core::SampleVerdict::kTimeBackwards));
  out->rejected_duplicate(Rejected(c, core::SampleVerdict::kDuplicate));
  out->time_gaps(c.gaps);
  out->realignments(c.realignments);
  out->motions_lost(c.motions_lost);
  out->seq_gaps(status.stream.seq_gaps);
  out->seq_missing(status.stream.seq_missing);
  out->seq_out_of_order(status.stream.seq_out_of_order);
  out->writer_changes(status.stream.writer_changes);
  out->resets(status.stream.resets);
  out->foreign_readings(status.stream.foreign_readings);
  out->queue_dropped(status.stream.queue_dropped);
  out->poses_published(status.poses_published);
  out->restored(status.restored);
  out->outage_readings(status.outage_readings);
}

DeviceStatus FromMsg(const msg::DeviceStatus& status) {
  DeviceStatus out;
  out.device_id = status.device_id().to_string();
  out.stale = status.stale();
  out.last_sample_age_s = status.last_sample_age_s();
  out.last_t_ns = status.last_t_ns();
  core::SampleCounters& c = out.samples;
  c.received = status.received();
  c.accepted = status.accepted();
  Rejected(c, core::SampleVerdict::kNonFinite) = status.rejected_non_finite();
  Rejected(c, core::SampleVerdict::kOutOfRange) = status.rejected_out_of_range();
  Rejected(c, core::SampleVerdict::kTimeBackwards) = status.rejected_time_backwards();
  Rejected(c, core::SampleVerdict::kDuplicate) = status.rejected_duplicate();
  c.gaps = status.time_gaps();
  c.realignments = status.realignments();
  c.motions_lost = status.motions_lost();
  out.stream.seq_gaps = status.seq_gaps();
  out.stream.seq_missing = status.seq_missing();
  out.stream.seq_out_of_order = status.seq_out_of_order();
  out.stream.writer_changes = status.writer_changes();
  out.stream.resets = status.resets();
  out.stream.foreign_readings = status.foreign_readings();
  out.stream.queue_dropped = status.queue_dropped();
  out.poses_published = status.poses_published();
  out.restored = status.restored();
  out.outage_readings = status.outage_readings();
  return out;
}

namespace {

void ToMsg(const StageTiming& stage, msg::StageTiming* out) {
  out->mean_s(stage.mean_s);
  out->p99_s(stage.p99_s);
  out->max_s(stage.max_s);
}

StageTiming FromMsg(const msg::StageTiming& stage) {
  return {stage.mean_s(), stage.p99_s(), stage.max_s()};
}

void ToMsg(const TimingSplit& timing, msg::TimingSplit* out) {
  out->period_s(timing.period_s);
  out->readings(timing.readings);
  ToMsg(timing.dds_in, &out->dds_in());
  ToMsg(timing.queue, &out->queue());
  ToMsg(timing.estimator, &out->estimator());
  ToMsg(timing.dds_out, &out->dds_out());
  out->write_max_s(timing.write_max_s);
  out->write_max_topic(timing.write_max_topic.substr(0, 31));
  out->pass_max_s(timing.pass_max_s);
}

TimingSplit FromMsg(const msg::TimingSplit& timing) {
  TimingSplit out;
  out.period_s = timing.period_s();
  out.readings = timing.readings();
  out.dds_in = FromMsg(timing.dds_in());
  out.queue = FromMsg(timing.queue());
  out.estimator = FromMsg(timing.estimator());
  out.dds_out = FromMsg(timing.dds_out());
  out.write_max_s = timing.write_max_s();
  out.write_max_topic = timing.write_max_topic().to_string();
  out.pass_max_s = timing.pass_max_s();
  return out;
}

}  // namespace

void ToMsg(const ServiceStatus& status, msg::ServiceStatus* out) {
  out->service_id(status.service_id);
  out->stamp_ns(status.stamp_ns);
  out->uptime_s(status.uptime_s);
  out->max_devices(status.max_devices);
  out->devices_active(status.devices_active);
  out->devices_stale(status.devices_stale);
  out->devices_created(status.devices_created);
  out->devices_released(status.devices_released);
  out->devices_evicted(status.devices_evicted);
  out->devices_refused(status.devices_refused);
  out->samples_refused(status.samples_refused);
  out->samples_bad_device_id(status.samples_bad_device_id);
  out->samples_queue_overflow(status.samples_queue_overflow);
  out->messages_malformed(status.messages_malformed);
  out->samples_queue_share_dropped(status.samples_queue_share_dropped);
  out->queue_capacity(status.queue_capacity);
  out->queue_high_water(status.queue_high_water);
  out->dds_samples_lost(status.dds_samples_lost);
  out->dds_samples_rejected(status.dds_samples_rejected);
  out->received_total(status.received_total);
  out->accepted_total(status.accepted_total);
  out->rejected_total(status.rejected_total);
  out->seq_missing_total(status.seq_missing_total);
  out->poses_published_total(status.poses_published_total);
  out->publish_errors(status.publish_errors);
  out->devices_restored(status.devices_restored);
  out->state_restore_refused(status.state_restore_refused);
  out->state_saves(status.state_saves);
  out->state_save_errors(status.state_save_errors);
  out->ros2_rejected_bad_stamp(status.ros2_rejected_bad_stamp);
  out->ros2_rejected_no_gyro(status.ros2_rejected_no_gyro);
  out->ros2_rejected_no_accel(status.ros2_rejected_no_accel);
  out->readings_refused_not_partition(status.readings_refused_not_partition);
  out->readings_refused_unknown_writer(status.readings_refused_unknown_writer);
  ToMsg(status.timing, &out->timing());
  out->fleet_members(status.fleet_members);
  out->fleet_buckets_owned(status.fleet_buckets_owned);
  out->fleet_membership_changes(status.fleet_membership_changes);
  out->fleet_devices_adopted(status.fleet_devices_adopted);
  out->fleet_devices_handed_off(status.fleet_devices_handed_off);
  out->samples_stepped_on_receive(status.samples_stepped_on_receive);
  const std::size_t n = std::min(status.devices.size(), kMaxStatusDevices);
  out->devices().resize(n);
  for (std::size_t i = 0; i < n; ++i) ToMsg(status.devices[i], &out->devices()[i]);
}

ServiceStatus FromMsg(const msg::ServiceStatus& status) {
  ServiceStatus out;
  out.service_id = status.service_id().to_string();
  out.stamp_ns = status.stamp_ns();
  out.uptime_s = status.uptime_s();
  out.max_devices = status.max_devices();
  out.devices_active = status.devices_active();
  out.devices_stale = status.devices_stale();
  out.devices_created = status.devices_created();
  out.devices_released = status.devices_released();
  out.devices_evicted = status.devices_evicted();
  out.devices_refused = status.devices_refused();
  out.samples_refused = status.samples_refused();
  out.samples_bad_device_id = status.samples_bad_device_id();
  out.samples_queue_overflow = status.samples_queue_overflow();
  out.messages_malformed = status.messages_malformed();
  out.samples_queue_share_dropped = status.samples_queue_share_dropped();
  out.queue_capacity = status.queue_capacity();
  out.queue_high_water = status.queue_high_water();
  out.dds_samples_lost = status.dds_samples_lost();
  out.dds_samples_rejected = status.dds_samples_rejected();
  out.received_total = status.received_total();
  out.accepted_total = status.accepted_total();
  out.rejected_total = status.rejected_total();
  out.seq_missing_total = status.seq_missing_total();
  out.poses_published_total = status.poses_published_total();
  out.publish_errors = status.publish_errors();
  out.devices_restored = status.devices_restored();
  out.state_restore_refused = status.state_restore_refused();
  out.state_saves = status.state_saves();
  out.state_save_errors = status.state_save_errors();
  out.ros2_rejected_bad_stamp = status.ros2_rejected_bad_stamp();
  out.ros2_rejected_no_gyro = status.ros2_rejected_no_gyro();
  out.ros2_rejected_no_accel = status.ros2_rejected_no_accel();
  out.readings_refused_not_partition = status.readings_refused_not_partition();
  out.readings_refused_unknown_writer = status.readings_refused_unknown_writer();
  out.timing = FromMsg(status.timing());
  out.fleet_members = status.fleet_members();
  out.fleet_buckets_owned = status.fleet_buckets_owned();
  out.fleet_membership_changes = status.fleet_membership_changes();
  out.fleet_devices_adopted = status.fleet_devices_adopted();
  out.fleet_devices_handed_off = status.fleet_devices_handed_off();
  out.samples_stepped_on_receive = status.samples_stepped_on_receive();
  out.devices.reserve(status.devices().size());
  for (const msg::DeviceStatus& d : status.devices()) out.devices.push_back(FromMsg(d));
  return out;
}

}  // namespace imupos::dds
