// imupos::config — the one configuration of imupos: estimator settings (declared in the core)
// and service settings, each key declared once with default, range, unit and a sentence.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "imupos/core/estimator_config.hpp"

namespace imupos::config {

// Settings of the DDS service (not used by the core or the offline tools).
struct ServiceConfig {
  std::int32_t domain_id = 0;
  // Fast DDS XML QoS profile; empty: the shipped config/imupos_qos.xml.
  std::string qos_profile_file;
  // Participant profile imupos_participant_<dds_profile> of that file: network, network_udp,
  // loopback or loopback_udp (imupos::dds::kDdsProfile*), or one of the file's own.
  std::string dds_profile = "network";
  // The interfaces (IPv4 addresses of this host, comma-separated) DDS's UDP may use: applied as
  // the interface allow-list of that profile's UDPv4 transport (docs/security.md, "Network
  // exposure"). Empty: the profile's own choice (network: every interface).
  std::string dds_interfaces;
  // Hot standby: several services on one domain, the subscribers taking each device's pose, bias
  // and stillness from the strongest alive one (DDS EXCLUSIVE ownership): this service's
  // ownership strength, and the liveliness lease its writers promise (a dead one is passed over
  // once the subscribers' lease runs out).
  std::int32_t ownership_strength = 100;
  double liveliness_lease_s = 0.1;
  std::int32_t max_devices = 64;
  // Hand-over queue entries (readings) between the DDS threads and the worker.
  std::int32_t queue_capacity = 16384;
  // How long the worker polls the empty queue before it sleeps (us; 0: it sleeps at once).
  std::int32_t worker_spin_us = 0;
  // Readings stepped on the DDS receive thread while the worker is idle (no hand-off).
  bool step_on_receive = false;
  // Memory one device's estimator may hold (MiB): caps 1024 devices at 1 GiB.
  double device_memory_mb = 2.0;
  double stale_after_s = 2.0;  // a device silent this long is reported stale
  // A second writer's readings are refused while the device's owner sent within this long.
  double writer_takeover_s = 2.0;
  // Where each device's learned state is kept across restarts (one file per device, written
  // atomically); empty: nothing is kept.
  std::string state_dir;
  double state_save_period_s = 1.0;  // a device's state is written at most this often
  double state_max_age_s = 3600.0;   // an older state is not used
  double release_after_s = 30.0;     // ... and this long is released (estimator freed)
  double pose_rate_hz = 0.0;         // 0: a pose for every accepted sample; else decimated
  // Where poses go: "pose" (imupos/pose, one message per pose), "pose_batch" (imupos/pose_batch,
  // a device's consecutive poses per message) or "both".
  std::string pose_output = "pose";
  // Poses per imupos/pose_batch message at most; a batch also goes out when the worker has
  // nothing more queued, so it never waits for readings that are not there.
  std::int32_t pose_batch_max = 64;
  double status_period_s = 1.0;    // status topic period
  std::string log_level = "info";  // error | warn | info | debug
};

// ROS 2 interoperability of the service (docs/ros2.md): sensor_msgs/Imu in, nav_msgs/Odometry
// and geometry_msgs/PoseStamped out, per configured device, on ROS 2 topic and type names. Off
// by default.
struct Ros2Config {
  bool enabled = false;
  // ROS namespace of the topics: /<namespace>/<device>/{imu,odom,pose}; empty: /<device>/...
  std::string ros_namespace = "imupos";
  // The devices, comma-separated: "imu0, imu1" reads /<namespace>/imu0/imu; "imu0=/camera/imu"
  // reads that topic for device imu0. Each gets odom and pose outputs. Parsed by Ros2Devices.
  std::string devices;
  // header.frame_id of the outputs (the nav frame), and Odometry::child_frame_id (the body);
  // "{device}" in either is replaced by the device id.
  std::string frame_id = "odom";
  std::string child_frame_id = "{device}";
  // Variance of each axis of the angular rate in Odometry's twist covariance (rad^2/s^2).
  double angular_rate_var_rad2_s2 = 1e-4;
};

// DDS Security of the service's participant (docs/security.md): authentication, access control
// and encryption with Fast DDS's builtin plugins, from the files scripts/security.sh makes. Off
// by default (the open local demo); when enabled, each file must be readable at load.
struct SecurityConfig {
  bool enabled = false;
  std::string identity_ca;           // PEM: the CA that signs the participants' identities
  std::string identity_certificate;  // PEM: the service's certificate
  std::string private_key;           // PEM: its private key
  std::string permissions_ca;        // PEM: the CA that signs governance and permissions
  std::string governance;            // S/MIME-signed governance document
  std::string permissions;           // S/MIME-signed permissions of the service
  // With enabled: a reading is refused unless its device_id is one its writer's partitions
  // device/<id> name (docs/security.md, "Binding a device id to a device identity").
  bool bind_device_ids = true;
};

// What an operator's tools watch (docs/operations.md): files the worker itself keeps up to date
// (liveness: it is turning; readiness: it has published its first status), for a container's
// health check or a supervisor. Off by default.
struct HealthConfig {
  // Rewritten by the worker every heartbeat_period_s: "<CLOCK_BOOTTIME ms> <pid>"; removed at a
  // clean stop. Empty: none.
  std::string heartbeat_file;
  double heartbeat_period_s = 1.0;
  // Written once the participant is up and the first status is published; removed at a clean
  // stop. Empty: none.
  std::string ready_file;
};

// A Prometheus endpoint (prometheus-cpp) with the status counters, queue depth, the worker's
// latency histogram and the publish errors. Off by default.
struct MetricsConfig {
  bool enabled = false;
  std::string listen = "127.0.0.1:9464";  // address:port; loopback by default
};

// Many services sharing the devices of one DDS domain (docs/scaling.md): each device id hashes to
// one of `buckets` buckets, each bucket is served by one live member (rendezvous hashing over
// the members' service ids), and each service reads only its buckets' readings through a
// content-filtered topic. The members find each other by heartbeats on imupos/fleet. Off by
// default: one service serves every device, as without it.
struct FleetConfig {
  bool enabled = false;
  // The fleet this service belongs to: members of other fleets on the domain are ignored.
  std::string name = "imupos";
  std::int32_t buckets = 64;  // every member must use the same number
  double heartbeat_period_s = 0.2;
  double lease_s = 1.0;  // a member without a heartbeat for this long is gone
  // A member that loses a bucket (a new member came) serves it this much longer, so that the new
  // owner is reading before the old one stops: an overlap rather than a hole.
  double handoff_s = 0.5;
};

struct Config {
  core::EstimatorConfig estimator;
  ServiceConfig service;
  Ros2Config ros2;
  SecurityConfig security;
  HealthConfig health;
  MetricsConfig metrics;
  FleetConfig fleet;
};

// The addresses of service.dds_interfaces, in order (empty: no allow-list). A loaded Config always
// parses; text set in code that does not is an empty list.
std::vector<std::string> DdsInterfaces(const ServiceConfig& service);

// One entry of ros2.devices.
struct Ros2Device {
  std::string device_id;
  std::string imu_topic;  // ROS topic name, absolute ("/imupos/imu0/imu")
};

// The entries of ros2.devices with each input topic resolved against the namespace; on a bad
// list, empty with *error saying why (the loader reports it; a loaded Config always parses).
std::vector<Ros2Device> Ros2Devices(const Ros2Config& ros2, std::string* error = nullptr);

}  // namespace imupos::config

namespace imupos::config {

// The outcome of loading: ok, or every problem found, each "key = value: rule (unit)".
struct LoadResult {
  bool ok = false;
  Config config;
  std::vector<std::string> errors;
  // What loaded but should be changed, one sentence each, for the programs to print at start:
  // a key given under its old name ("bias.median_window is renamed bias.rest_window; use the
  // new name"). Filled whether or not the load is ok.
  std::vector<std::string> notices;
};

// Parses YAML text / a YAML file over the defaults. Keys not given keep their defaults; unknown
// keys, wrong types and out-of-range values are errors. Never throws.
// Every problem is listed, in document order, then the cross-key rules; when any is found, ok is
// false and config holds the defaults (nothing half-loaded can be used by mistake). An empty
// document gives the defaults. A key may be written nested (`stillness:` / `  t_stop_max_s: 1`)
// or dotted at the top level (`stillness.t_stop_max_s: 1`), but only once. A key renamed is still
// read under its old name, with a notice; given under both names, it is an error naming both.
LoadResult LoadString(const std::string& yaml_text);
LoadResult LoadFile(const std::string& path);

// The effective configuration as YAML (every key, with unit comments), for --print-config and
// the service's start-up log. LoadString(ToYaml(c)) gives c back.
std::string ToYaml(const Config& config);

// The errors of a failed load, one per line (each line ends in '\n'); empty when ok.
std::string DescribeErrors(const LoadResult& result);

// --- The key table, for tools, documentation and tests ---

enum class ValueType : std::uint8_t {
  kReal = 0,  // a finite YAML number
  kInteger,   // a YAML integer (decimal digits, optional sign)
  kBool,      // true | false
  kString,    // any scalar text
  kChoice,    // one of KeySpec::choices
};

// One end of a numeric range.
struct Bound {
  double value = 0.0;
  bool inclusive = true;
};

struct KeySpec {
  std::string key;  // "section.name", e.g. "stillness.t_stop_max_s"
  ValueType type = ValueType::kReal;
  std::string unit;           // "s", "m/s", "m/s^2", "rad/s", "Hz", "samples"; empty: no unit
  std::string text;           // one sentence saying what the key does
  std::string default_value;  // the default of Config{}, written as in YAML
  std::string range;          // the rule as text: "> 0", "[1, 1000000]", "statistical | paper"
  std::optional<Bound> min;   // kReal, kInteger
  std::optional<Bound> max;   // kReal, kInteger
  std::vector<std::string> choices;  // kChoice
};

// Every key, once, in the order of ToYaml and the shipped file (grouped by section).
const std::vector<KeySpec>& Spec();

// The value of one key in config, written as in YAML; nullopt for a key not in Spec().
std::optional<std::string> FormatValue(const Config& config, const std::string& key);

// Equal when every key of Spec() has the same value (doubles compared exactly).
bool operator==(const Config& a, const Config& b);
bool operator!=(const Config& a, const Config& b);

}  // namespace imupos::config
