// Round trips through the one IDL <-> imupos conversion point (imupos/dds/convert.hpp), and
// through CDR serialisation, so that every double reaches a subscriber bit for bit.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <cmath>
#include <cstring>
#include <limits>

#include "imupos/dds/convert.hpp"
#include "imupos/idl/imuposPubSubTypes.h"

namespace imupos::dds {
namespace {

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool Same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Same(a.x(), b.x()) && Same(a.y(), b.y()) && Same(a.z(), b.z());
}
bool Same(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Same(a.w(), b.w()) && Same(a.x(), b.x()) && Same(a.y(), b.y()) && Same(a.z(), b.z());
}

// Awkward doubles: subnormal, negative zero, the largest, a value with every mantissa bit set.
constexpr double kSubnormal = std::numeric_limits<double>::denorm_min();
constexpr double kMax = std::numeric_limits<double>::max();
const double kOdd = std::nextafter(1.0, 2.0);

// Serialises with the generated type support and reads it back.
template <class PubSubType, class T>
T ThroughCdr(const T& in) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<T*>(&in))());
  EXPECT_TRUE(type.serialize(const_cast<T*>(&in), &payload));
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(Convert, ImuReadingRoundTrip) {
  core::ImuSample s;
  s.t_ns = -1234567890123;
  s.accel_m_s2 = {kSubnormal, -0.0, 9.80665};
  s.gyro_rad_s = {kOdd, -kMax, std::numeric_limits<double>::quiet_NaN()};
  msg::ImuReading m;
  ToMsg(s, 42, &m);
  EXPECT_EQ(m.seq(), 42u);
  EXPECT_FALSE(m.has_temperature());
  msg::Imu imu;
  imu.device_id("imu-007");
  imu.reading(m);
  const msg::Imu back = ThroughCdr<msg::ImuPubSubType>(imu);
  EXPECT_EQ(back.device_id().to_string(), "imu-007");
  const core::ImuSample r = ToCore(back.reading());
  EXPECT_EQ(r.t_ns, s.t_ns);
  EXPECT_TRUE(Same(r.accel_m_s2, s.accel_m_s2));
  EXPECT_TRUE(Same(r.gyro_rad_s, s.gyro_rad_s));
}

TEST(Convert, ImuBatchCarriesEveryReading) {
  msg::ImuBatch batch;
  batch.device_id("b");
  for (int i = 0; i < 64; ++i) {
    core::ImuSample s;
    s.t_ns = 1000 + i;
    s.accel_m_s2 = {i * 0.1, 0.0, 9.8};
    msg::ImuReading r;
    ToMsg(s, static_cast<std::uint64_t>(i), &r);
    batch.readings().push_back(r);
  }
  const msg::ImuBatch back = ThroughCdr<msg::ImuBatchPubSubType>(batch);
  ASSERT_EQ(back.readings().size(), 64u);
  for (int i = 0; i < 64; ++i) {
    EXPECT_EQ(back.readings()[i].seq(), static_cast<std::uint64_t>(i));
    EXPECT_TRUE(Same(ToCore(back.readings()[i]).accel_m_s2.x(), i * 0.1));
  }
}

TEST(Convert, PoseRoundTrip) {
  core::PoseEstimate p;
  p.t_ns = 987654321;
  p.valid = true;
  p.p_nav_m = {1.0 / 3.0, -kSubnormal, 1e300};
  p.v_nav_m_s = {-0.0, kOdd, -2.5};
  p.q_nav_body = Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3).normalized();
  p.still = true;
  p.time_since_zupt_s = 12.75;
  p.w_body_rad_s = {kOdd, -1e-300, 34.9};
  p.covariance.p_var_nav_m2 = {1e-12, kOdd, 4e6};
  p.covariance.v_var_nav_m2_s2 = {1e-6, 2.5e-3, kOdd};
  p.covariance.att_var_nav_rad2 = {kOdd, 3e-9, 1e-300};
  msg::Pose m;
  m.device_id("dev");
  ToMsg(p, 77, &m);
  EXPECT_EQ(m.source_seq(), 77u);
  EXPECT_EQ(m.frame().to_string(), kPoseFrame);
  // Hamilton, w first: the IDL's w is Eigen's w, not its first storage element.
  EXPECT_TRUE(Same(m.q_nav_body().w(), p.q_nav_body.w()));
  const core::PoseEstimate r = ToCore(ThroughCdr<msg::PosePubSubType>(m));
  EXPECT_EQ(r.t_ns, p.t_ns);
  EXPECT_EQ(r.valid, p.valid);
  EXPECT_TRUE(Same(r.p_nav_m, p.p_nav_m));
  EXPECT_TRUE(Same(r.v_nav_m_s, p.v_nav_m_s));
  EXPECT_TRUE(Same(r.q_nav_body, p.q_nav_body));
  EXPECT_EQ(r.still, p.still);
  EXPECT_TRUE(Same(r.time_since_zupt_s, p.time_since_zupt_s));
  EXPECT_TRUE(Same(r.w_body_rad_s, p.w_body_rad_s));
  EXPECT_TRUE(Same(r.covariance.p_var_nav_m2, p.covariance.p_var_nav_m2));
  EXPECT_TRUE(Same(r.covariance.v_var_nav_m2_s2, p.covariance.v_var_nav_m2_s2));
  EXPECT_TRUE(Same(r.covariance.att_var_nav_rad2, p.covariance.att_var_nav_rad2));
}

TEST(Convert, BiasRoundTrip) {
  core::BiasEstimate b;
  b.valid = true;
  b.accepted = false;
  b.reject_reason = "spread above max_spread_ratio";
  b.accel_nav_m_s2 = {1e-3, -2e-3, kSubnormal};
  b.gyro_body_rad_s = {kOdd, -0.0, 4e-5};
  b.accel_spread_m_s2 = {0.01, 0.02, 0.03};
  b.gyro_spread_rad_s = {1e-4, 2e-4, 3e-4};
  b.gravity_m_s2 = 9.80665;
  b.sample_count = 1024;
  b.window_start_ns = 5'000'000'000;
  b.window_end_ns = 6'000'000'000;
  b.sequence = 3;
  msg::Bias m;
  ToMsg(b, 9, 6'000'000'000, &m);
  const msg::Bias back = ThroughCdr<msg::BiasPubSubType>(m);
  EXPECT_EQ(back.source_seq(), 9u);
  EXPECT_EQ(back.t_ns(), 6'000'000'000);
  const core::BiasEstimate r = ToCore(back);
  EXPECT_EQ(r.valid, b.valid);
  EXPECT_EQ(r.accepted, b.accepted);
  EXPECT_STREQ(r.reject_reason, b.reject_reason);
  EXPECT_TRUE(Same(r.accel_nav_m_s2, b.accel_nav_m_s2));
  EXPECT_TRUE(Same(r.gyro_body_rad_s, b.gyro_body_rad_s));
  EXPECT_TRUE(Same(r.accel_spread_m_s2, b.accel_spread_m_s2));
  EXPECT_TRUE(Same(r.gyro_spread_rad_s, b.gyro_spread_rad_s));
  EXPECT_TRUE(Same(r.gravity_m_s2, b.gravity_m_s2));
  EXPECT_EQ(r.sample_count, b.sample_count);
  EXPECT_EQ(r.window_start_ns, b.window_start_ns);
  EXPECT_EQ(r.window_end_ns, b.window_end_ns);
  EXPECT_EQ(r.sequence, b.sequence);
}

TEST(Convert, StillnessRoundTrip) {
  for (core::MotionState state :
       {core::MotionState::kUnaligned, core::MotionState::kStill, core::MotionState::kMoving}) {
    core::StillnessInfo s;
    s.state = state;
    s.still = state == core::MotionState::kStill;
    s.statistic = kOdd;
    s.threshold = 3.0;
    s.time_in_state_s = 0.125;
    s.transitions = 17;
    s.implausible_tilt_drifts = 3;
    s.level_floor_stops = 11;
    s.threshold_raised = true;
    msg::Stillness m;
    ToMsg(s, 5, 123, &m);
    const core::StillnessInfo r = ToCore(ThroughCdr<msg::StillnessPubSubType>(m));
    EXPECT_EQ(r.state, s.state);
    EXPECT_EQ(r.still, s.still);
    EXPECT_TRUE(Same(r.statistic, s.statistic));
    EXPECT_TRUE(Same(r.threshold, s.threshold));
    EXPECT_TRUE(Same(r.time_in_state_s, s.time_in_state_s));
    EXPECT_EQ(r.transitions, s.transitions);
    EXPECT_EQ(r.implausible_tilt_drifts, s.implausible_tilt_drifts);
    EXPECT_EQ(r.level_floor_stops, s.level_floor_stops);
    EXPECT_EQ(r.threshold_raised, s.threshold_raised);
  }
}

std::uint64_t& Rejected(core::SampleCounters& c, core::SampleVerdict verdict) {
  return c.rejected[static_cast<std::size_t>(verdict)];
}

// A device status whose every counter differs from the others (a swapped pair would show).
DeviceStatus MakeDeviceStatus(const std::string& id, std::uint64_t base) {
  DeviceStatus d;
  d.device_id = id;
  d.stale = base % 2 == 1;
  d.last_sample_age_s = base == 0 ? kSubnormal : kOdd * static_cast<double>(base);
  d.last_t_ns = -static_cast<std::int64_t>(base) * 1'000'000'007;
  d.samples.received = base + 1;
  d.samples.accepted = base + 2;
  Rejected(d.samples, core::SampleVerdict::kNonFinite) = base + 3;
  Rejected(d.samples, core::SampleVerdict::kOutOfRange) = base + 4;
  Rejected(d.samples, core::SampleVerdict::kTimeBackwards) = base + 5;
  Rejected(d.samples, core::SampleVerdict::kDuplicate) = base + 6;
  d.samples.gaps = base + 7;
  d.samples.realignments = base + 8;
  d.samples.motions_lost = base + 15;
  d.stream.seq_gaps = base + 9;
  d.stream.seq_missing = base + 10;
  d.stream.seq_out_of_order = base + 11;
  d.stream.writer_changes = base + 12;
  d.stream.resets = base + 13;
  d.stream.foreign_readings = base + 16;
  d.stream.queue_dropped = base + 17;
  d.poses_published = std::numeric_limits<std::uint64_t>::max() - base;
  d.restored = base % 2 == 0;
  d.outage_readings = base + 18;
  return d;
}

void ExpectSame(const DeviceStatus& r, const DeviceStatus& d) {
  EXPECT_EQ(r.device_id, d.device_id);
  EXPECT_EQ(r.stale, d.stale);
  EXPECT_TRUE(Same(r.last_sample_age_s, d.last_sample_age_s));
  EXPECT_EQ(r.last_t_ns, d.last_t_ns);
  EXPECT_EQ(r.samples.received, d.samples.received);
  EXPECT_EQ(r.samples.accepted, d.samples.accepted);
  EXPECT_EQ(r.samples.rejected, d.samples.rejected);
  EXPECT_EQ(r.samples.gaps, d.samples.gaps);
  EXPECT_EQ(r.samples.realignments, d.samples.realignments);
  EXPECT_EQ(r.samples.motions_lost, d.samples.motions_lost);
  EXPECT_EQ(r.stream.seq_gaps, d.stream.seq_gaps);
  EXPECT_EQ(r.stream.seq_missing, d.stream.seq_missing);
  EXPECT_EQ(r.stream.seq_out_of_order, d.stream.seq_out_of_order);
  EXPECT_EQ(r.stream.writer_changes, d.stream.writer_changes);
  EXPECT_EQ(r.stream.resets, d.stream.resets);
  EXPECT_EQ(r.stream.foreign_readings, d.stream.foreign_readings);
  EXPECT_EQ(r.stream.queue_dropped, d.stream.queue_dropped);
  EXPECT_EQ(r.poses_published, d.poses_published);
  EXPECT_EQ(r.restored, d.restored);
  EXPECT_EQ(r.outage_readings, d.outage_readings);
}

ServiceStatus MakeServiceStatus() {
  ServiceStatus s;
  s.service_id = "imupos-east-07";
  s.stamp_ns = 1'767'225'600'123'456'789;
  s.uptime_s = kOdd;
  s.max_devices = 64;
  s.devices_active = 2;
  s.devices_stale = 1;
  s.devices_created = 101;
  s.devices_released = 99;
  s.devices_evicted = 98;
  s.devices_refused = 3;
  s.samples_refused = 104;
  s.samples_bad_device_id = 105;
  s.samples_queue_overflow = 106;
  s.samples_queue_share_dropped = 105;
  s.messages_malformed = 104;
  s.queue_capacity = 16384;
  s.queue_high_water = 16383;
  s.dds_samples_lost = 107;
  s.dds_samples_rejected = 108;
  s.received_total = 109;
  s.accepted_total = 110;
  s.rejected_total = 111;
  s.seq_missing_total = 112;
  s.poses_published_total = 113;
  s.publish_errors = 114;
  s.devices_restored = 115;
  s.state_restore_refused = 116;
  s.state_saves = 117;
  s.state_save_errors = 118;
  s.ros2_rejected_bad_stamp = 119;
  s.ros2_rejected_no_gyro = 120;
  s.ros2_rejected_no_accel = 121;
  s.readings_refused_not_partition = 131;
  s.readings_refused_unknown_writer = 137;
  s.fleet_members = 3;
  s.fleet_buckets_owned = 22;
  s.fleet_membership_changes = 122;
  s.fleet_devices_adopted = 123;
  s.fleet_devices_handed_off = 124;
  s.samples_stepped_on_receive = 125;
  s.devices = {MakeDeviceStatus("alpha", 0), MakeDeviceStatus("0123456789abcde", 100)};
  return s;
}

TEST(Convert, ServiceStatusRoundTrip) {
  const ServiceStatus s = MakeServiceStatus();
  msg::ServiceStatus m;
  ToMsg(s, &m);
  const ServiceStatus r = FromMsg(ThroughCdr<msg::ServiceStatusPubSubType>(m));
  EXPECT_EQ(r.service_id, s.service_id);
  EXPECT_EQ(r.stamp_ns, s.stamp_ns);
  EXPECT_TRUE(Same(r.uptime_s, s.uptime_s));
  EXPECT_EQ(r.max_devices, s.max_devices);
  EXPECT_EQ(r.devices_active, s.devices_active);
  EXPECT_EQ(r.devices_stale, s.devices_stale);
  EXPECT_EQ(r.devices_created, s.devices_created);
  EXPECT_EQ(r.devices_released, s.devices_released);
  EXPECT_EQ(r.devices_evicted, s.devices_evicted);
  EXPECT_EQ(r.devices_refused, s.devices_refused);
  EXPECT_EQ(r.samples_refused, s.samples_refused);
  EXPECT_EQ(r.samples_bad_device_id, s.samples_bad_device_id);
  EXPECT_EQ(r.samples_queue_overflow, s.samples_queue_overflow);
  EXPECT_EQ(r.samples_queue_share_dropped, s.samples_queue_share_dropped);
  EXPECT_EQ(r.messages_malformed, s.messages_malformed);
  EXPECT_EQ(r.queue_capacity, s.queue_capacity);
  EXPECT_EQ(r.queue_high_water, s.queue_high_water);
  EXPECT_EQ(r.dds_samples_lost, s.dds_samples_lost);
  EXPECT_EQ(r.dds_samples_rejected, s.dds_samples_rejected);
  EXPECT_EQ(r.received_total, s.received_total);
  EXPECT_EQ(r.accepted_total, s.accepted_total);
  EXPECT_EQ(r.rejected_total, s.rejected_total);
  EXPECT_EQ(r.seq_missing_total, s.seq_missing_total);
  EXPECT_EQ(r.poses_published_total, s.poses_published_total);
  EXPECT_EQ(r.publish_errors, s.publish_errors);
  EXPECT_EQ(r.devices_restored, s.devices_restored);
  EXPECT_EQ(r.state_restore_refused, s.state_restore_refused);
  EXPECT_EQ(r.state_saves, s.state_saves);
  EXPECT_EQ(r.state_save_errors, s.state_save_errors);
  EXPECT_EQ(r.ros2_rejected_bad_stamp, s.ros2_rejected_bad_stamp);
  EXPECT_EQ(r.ros2_rejected_no_gyro, s.ros2_rejected_no_gyro);
  EXPECT_EQ(r.ros2_rejected_no_accel, s.ros2_rejected_no_accel);
  EXPECT_EQ(r.readings_refused_not_partition, s.readings_refused_not_partition);
  EXPECT_EQ(r.readings_refused_unknown_writer, s.readings_refused_unknown_writer);
  EXPECT_EQ(r.fleet_members, s.fleet_members);
  EXPECT_EQ(r.fleet_buckets_owned, s.fleet_buckets_owned);
  EXPECT_EQ(r.fleet_membership_changes, s.fleet_membership_changes);
  EXPECT_EQ(r.fleet_devices_adopted, s.fleet_devices_adopted);
  EXPECT_EQ(r.fleet_devices_handed_off, s.fleet_devices_handed_off);
  EXPECT_EQ(r.samples_stepped_on_receive, s.samples_stepped_on_receive);
  ASSERT_EQ(r.devices.size(), s.devices.size());
  for (std::size_t i = 0; i < s.devices.size(); ++i) ExpectSame(r.devices[i], s.devices[i]);
}

TEST(Convert, DeviceStatusCountersLandInTheirIdlFields) {
  // The rejection reasons are an array in the core and named fields in the IDL.
  const DeviceStatus d = MakeDeviceStatus("dev", 20);
  msg::DeviceStatus m;
  ToMsg(d, &m);
  EXPECT_EQ(m.received(), 21u);
  EXPECT_EQ(m.accepted(), 22u);
  EXPECT_EQ(m.rejected_non_finite(), 23u);
  EXPECT_EQ(m.rejected_out_of_range(), 24u);
  EXPECT_EQ(m.rejected_time_backwards(), 25u);
  EXPECT_EQ(m.rejected_duplicate(), 26u);
  EXPECT_EQ(m.time_gaps(), 27u);
  EXPECT_EQ(m.realignments(), 28u);
  EXPECT_EQ(m.seq_gaps(), 29u);
  EXPECT_EQ(m.seq_missing(), 30u);
  EXPECT_EQ(m.seq_out_of_order(), 31u);
  EXPECT_EQ(m.writer_changes(), 32u);
  EXPECT_EQ(m.resets(), 33u);
  ExpectSame(FromMsg(m), d);
}

TEST(Convert, ServiceStatusReusesItsDeviceListAndKeepsTheIdlBound) {
  ServiceStatus s = MakeServiceStatus();
  msg::ServiceStatus m;
  ToMsg(s, &m);
  ASSERT_EQ(m.devices().size(), 2u);
  s.devices.resize(1);
  ToMsg(s, &m);  // fewer devices than last time: the list shrinks
  ASSERT_EQ(m.devices().size(), 1u);
  EXPECT_EQ(m.devices()[0].device_id().to_string(), "alpha");
  s.devices.assign(kMaxStatusDevices + 1, MakeDeviceStatus("many", 1));
  ToMsg(s, &m);
  EXPECT_EQ(m.devices().size(), kMaxStatusDevices);
  EXPECT_EQ(FromMsg(ThroughCdr<msg::ServiceStatusPubSubType>(m)).devices.size(), kMaxStatusDevices);
}

TEST(Convert, DeviceIdBoundIsTheSmallStringBuffer) {
  // Deserialisation goes through a std::string: ids within the bound stay in its inline buffer.
  EXPECT_LE(kMaxDeviceIdLength, std::string().capacity());
  msg::Imu imu;
  imu.device_id("0123456789abcdefXYZ");  // longer than the bound: cut by the generated type
  EXPECT_EQ(imu.device_id().size(), kMaxDeviceIdLength);
}

}  // namespace
}  // namespace imupos::dds
