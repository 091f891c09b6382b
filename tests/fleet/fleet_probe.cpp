// The fleet test's observer (tests/fleet/fleet_test.sh): reads imupos/status and imupos/pose as a
// client would and answers, on stdout, the commands it reads on stdin, one per line:
//   settle S N      wait at most S s until each of the --devices devices is served by exactly one
//                   of N members (its poses_published grew on one status only over the last
//                   --window s) and print "SETTLED ..." with the devices per member
//   steady S        after one --window, for S s every device served by exactly one member, none
//                   missing: "STEADY ...", after an "UNSERVED ..." and an "UNSERVED_END ..." line
//                   per device found unserved (what the observer knew of it then and at the end)
//   stop ID S       member ID is being stopped now: wait at most S s until each of its devices
//                   is served by another member and its poses reach this client from that one,
//                   and print "TAKEOVER ..." with the times (from now) and the overlap
//   quit            exit 0 when every command passed, else 1
// Figures are times on this process's steady clock; the status period bounds their resolution
// on the service side, the pose rate on the client side.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imuposPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

namespace {

double Now() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }
// Wall time, to match the services' log lines.
double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

using Prefix = std::array<unsigned char, 12>;
Prefix PrefixOf(const fdds::InstanceHandle_t& handle) {
  Prefix p{};
  std::memcpy(p.data(), handle.value, p.size());
  return p;
}

// What the probe has seen, guarded by one mutex (Fast DDS's threads write, the command loop reads).
struct Seen {
  std::mutex mutex;
  std::map<Prefix, std::string> service_of;  // participant GUID prefix -> service_id
  // device -> service -> last poses_published, and when it last grew (probe clock)
  struct Serving {
    std::uint64_t published = 0;
    double grew_at = -1.0;
    double first_grew_at = -1.0;
  };
  std::map<std::string, std::map<std::string, Serving>> serving;
  // device -> service -> time of the last pose this client received from it
  std::map<std::string, std::map<std::string, double>> pose_at;
  std::uint64_t poses_unattributed = 0;
  std::map<std::string, imupos::dds::ServiceStatus> last_status;  // devices left out
  // member -> when its last status arrived, and the longest gap between two of its statuses
  // since the gaps were last cleared (probe clock)
  std::map<std::string, double> status_at;
  std::map<std::string, double> status_gap;
};

class StatusListener : public fdds::DataReaderListener {
 public:
  explicit StatusListener(Seen* seen) : seen_(seen) {}
  std::uint64_t taken() const { return taken_.load(); }
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      taken_.fetch_add(1);
      const imupos::dds::ServiceStatus status = imupos::dds::FromMsg(msg_);
      const double now = Now();
      std::lock_guard<std::mutex> lock(seen_->mutex);
      seen_->service_of[PrefixOf(info.publication_handle)] = status.service_id;
      imupos::dds::ServiceStatus& last = seen_->last_status[status.service_id];
      last = status;
      last.devices.clear();
      const auto at = seen_->status_at.find(status.service_id);
      if (at != seen_->status_at.end()) {
        double& gap = seen_->status_gap[status.service_id];
        gap = std::max(gap, now - at->second);
      }
      seen_->status_at[status.service_id] = now;
      for (const imupos::dds::DeviceStatus& d : status.devices) {
        Seen::Serving& s = seen_->serving[d.device_id][status.service_id];
        if (d.poses_published > s.published || (d.poses_published > 0 && s.grew_at < 0)) {
          if (s.grew_at < 0 || now - s.grew_at > 5.0) s.first_grew_at = now;
          s.grew_at = now;
        }
        s.published = d.poses_published;
      }
    }
  }

 private:
  Seen* seen_;
  imupos::msg::ServiceStatus msg_;
  std::atomic<std::uint64_t> taken_{0};
};

class PoseListener : public fdds::DataReaderListener {
 public:
  explicit PoseListener(Seen* seen) : seen_(seen) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const double now = Now();
      std::lock_guard<std::mutex> lock(seen_->mutex);
      const auto it = seen_->service_of.find(PrefixOf(info.publication_handle));
      if (it == seen_->service_of.end()) {
        ++seen_->poses_unattributed;
        continue;
      }
      seen_->pose_at[msg_.device_id().to_string()][it->second] = now;
    }
  }

 private:
  Seen* seen_;
  imupos::msg::Pose msg_;
};

struct Args {
  int domain = 0;
  std::string dds_profile = "loopback";
  int devices = 0;
  double window_s = 1.0;
};

// Per device, the members whose poses_published grew within window_s of now.
std::map<std::string, std::vector<std::string>> Servers(Seen& seen, double now, double window_s) {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& [device, by_service] : seen.serving) {
    for (const auto& [service, s] : by_service) {
      if (s.grew_at >= 0 && now - s.grew_at <= window_s) out[device].push_back(service);
    }
  }
  return out;
}

struct Census {
  std::size_t served_once = 0;
  std::size_t served_twice = 0;
  std::size_t missing = 0;
  std::size_t client_missing = 0;  // no pose reached this client within the window
  std::map<std::string, std::size_t> per_member;
  std::string Text() const {
    std::ostringstream o;
    o << "devices=" << served_once + served_twice << " once=" << served_once
      << " twice=" << served_twice << " missing=" << missing << " client_missing=" << client_missing
      << " per_member";
    for (const auto& [m, n] : per_member) o << " " << m << ":" << n;
    return o.str();
  }
};

Census Count(Seen& seen, const Args& args, double now) {
  Census c;
  const auto servers = Servers(seen, now, args.window_s);
  for (const auto& [device, members] : servers) {
    if (members.size() == 1) ++c.served_once;
    if (members.size() > 1) ++c.served_twice;
    for (const std::string& m : members) ++c.per_member[m];
  }
  // Missing: no member's poses_published of the device grew within the window (the service
  // side). What reached this client is counted apart: on a loaded machine the client itself
  // falls behind, which says nothing of the fleet.
  const std::size_t served = c.served_once + c.served_twice;
  c.missing = served < static_cast<std::size_t>(args.devices) ? args.devices - served : 0;
  std::size_t posed = 0;
  for (const auto& [device, by_service] : seen.pose_at) {
    bool recent = false;
    for (const auto& [service, at] : by_service) recent = recent || now - at <= args.window_s;
    if (recent) ++posed;
  }
  c.client_missing = posed < static_cast<std::size_t>(args.devices) ? args.devices - posed : 0;
  return c;
}

bool Settle(Seen& seen, const Args& args, double timeout_s, std::size_t members) {
  const double start = Now();
  while (Now() - start < timeout_s) {
    {
      std::lock_guard<std::mutex> lock(seen.mutex);
      const Census c = Count(seen, args, Now());
      if (c.served_once == static_cast<std::size_t>(args.devices) && c.served_twice == 0 &&
          c.missing == 0 && c.per_member.size() == members) {
        std::printf("SETTLED after_s=%.2f %s\n", Now() - start, c.Text().c_str());
        return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::lock_guard<std::mutex> lock(seen.mutex);
  std::printf("SETTLE_FAILED %s\n", Count(seen, args, Now()).Text().c_str());
  return false;
}

// What the observer knows of a device no member is seen serving, for a failure to explain
// itself: per member, its last poses_published, when it last grew and when its last pose reached
// this client; per member, the age of its last status and what it said of the fleet.
std::string Explain(Seen& seen, const std::string& device, double now) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << device << " wall=" << WallNow();
  for (const auto& [service, s] : seen.serving[device]) {
    o << " " << service << ":published=" << s.published
      << ",grew_ago=" << (s.grew_at < 0 ? -1.0 : now - s.grew_at);
  }
  for (const auto& [service, at] : seen.pose_at[device]) {
    o << " " << service << ":pose_ago=" << now - at;
  }
  for (const auto& [service, st] : seen.last_status) {
    o << " status[" << service << " ago=" << now - seen.status_at[service]
      << " gap_max=" << seen.status_gap[service] << " members=" << st.fleet_members
      << " owned=" << st.fleet_buckets_owned << " changes=" << st.fleet_membership_changes
      << " adopted=" << st.fleet_devices_adopted << " handed_off=" << st.fleet_devices_handed_off
      << " active=" << st.devices_active << "]";
  }
  return o.str();
}

bool Steady(Seen& seen, const Args& args, double duration_s) {
  // What grew before the window says nothing of now (an overlap just ended).
  std::this_thread::sleep_for(std::chrono::duration<double>(args.window_s));
  const double start = Now();
  std::size_t worst_twice = 0;
  std::size_t worst_missing = 0;
  std::size_t worst_client_missing = 0;
  Census last;
  std::map<std::string, std::string> unserved;  // device -> Explain when first seen unserved
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.status_gap.clear();
  }
  while (Now() - start < duration_s) {
    {
      std::lock_guard<std::mutex> lock(seen.mutex);
      const double now = Now();
      last = Count(seen, args, now);
      if (last.missing > 0) {
        const auto servers = Servers(seen, now, args.window_s);
        for (const auto& [device, by_service] : seen.serving) {
          if (servers.count(device) == 0 && unserved.count(device) == 0) {
            unserved[device] = Explain(seen, device, now);
          }
        }
      }
      worst_twice = std::max(worst_twice, last.served_twice);
      worst_missing = std::max(worst_missing, last.missing);
      worst_client_missing = std::max(worst_client_missing, last.client_missing);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const bool ok = worst_twice == 0 && worst_missing == 0;
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const auto& [device, text] : unserved) {
      std::printf("UNSERVED %s\nUNSERVED_END %s\n", text.c_str(),
                  Explain(seen, device, Now()).c_str());
    }
  }
  std::printf(
      "STEADY %s seconds=%.1f worst_twice=%zu worst_missing=%zu worst_client_missing=%zu %s\n",
      ok ? "ok" : "FAILED", duration_s, worst_twice, worst_missing, worst_client_missing,
      last.Text().c_str());
  return ok;
}

bool Takeover(Seen& seen, const Args& args, const std::string& victim, double timeout_s) {
  const double t0 = Now();
  std::vector<std::string> devices;
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const auto& [device, members] : Servers(seen, t0, args.window_s)) {
      if (std::find(members.begin(), members.end(), victim) != members.end()) {
        devices.push_back(device);
      }
    }
  }
  // Per device: when another member's poses_published first grew after t0 (service side) and
  // when this client first received a pose from another member after t0 (client side).
  std::map<std::string, double> served_at;
  std::map<std::string, double> pose_from_new_at;
  std::map<std::string, double> victim_last_at;
  std::map<std::string, double> victim_last_pose_at;  // the last pose received from the victim
  while (Now() - t0 < timeout_s &&
         (served_at.size() < devices.size() || pose_from_new_at.size() < devices.size())) {
    {
      std::lock_guard<std::mutex> lock(seen.mutex);
      for (const std::string& device : devices) {
        for (const auto& [service, s] : seen.serving[device]) {
          if (service == victim) {
            victim_last_at[device] = s.grew_at;
          } else if (s.grew_at > t0 && served_at.count(device) == 0) {
            served_at[device] = s.first_grew_at > t0 ? s.first_grew_at : s.grew_at;
          }
        }
        for (const auto& [service, at] : seen.pose_at[device]) {
          if (service == victim) victim_last_pose_at[device] = at;
          if (service != victim && at > t0 && pose_from_new_at.count(device) == 0) {
            pose_from_new_at[device] = at;
          }
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The overlap: the victim's poses_published still growing after the new member's began, once
  // the victim's last statuses are in (it stops within lease + hand-off of the stop).
  std::this_thread::sleep_for(std::chrono::seconds(2));
  double max_overlap = 0.0;
  std::size_t overlapped = 0;
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const auto& [device, at] : served_at) {
      const double last = seen.serving[device][victim].grew_at;
      if (last > at) {
        ++overlapped;
        max_overlap = std::max(max_overlap, last - at);
      }
    }
  }
  auto stats = [](const std::map<std::string, double>& at, double from, double* p50, double* max) {
    std::vector<double> v;
    for (const auto& [d, t] : at) v.push_back(t - from);
    std::sort(v.begin(), v.end());
    *p50 = v.empty() ? -1 : v[v.size() / 2];
    *max = v.empty() ? -1 : v.back();
  };
  double served_p50, served_max, pose_p50, pose_max;
  stats(served_at, t0, &served_p50, &served_max);
  stats(pose_from_new_at, t0, &pose_p50, &pose_max);
  // The client's hole: from the victim's last pose to the new server's first, per device.
  std::vector<double> holes;
  for (const auto& [device, at] : pose_from_new_at) {
    const auto last = victim_last_pose_at.find(device);
    if (last != victim_last_pose_at.end()) holes.push_back(at - last->second);
  }
  std::sort(holes.begin(), holes.end());
  const double hole_p50 = holes.empty() ? -1 : holes[holes.size() / 2];
  const double hole_max = holes.empty() ? -1 : holes.back();
  const bool ok = !devices.empty() && served_at.size() == devices.size() &&
                  pose_from_new_at.size() == devices.size();
  std::printf(
      "TAKEOVER %s victim=%s devices=%zu served=%zu service_side_p50_s=%.2f "
      "service_side_max_s=%.2f "
      "poses_reached=%zu client_side_p50_s=%.2f client_side_max_s=%.2f overlapped=%zu "
      "max_overlap_s=%.2f pose_hole_p50_s=%.2f pose_hole_max_s=%.2f\n",
      ok ? "ok" : "FAILED", victim.c_str(), devices.size(), served_at.size(), served_p50,
      served_max, pose_from_new_at.size(), pose_p50, pose_max, overlapped, max_overlap, hole_p50,
      hole_max);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--domain")
      args.domain = std::stoi(value);
    else if (key == "--dds-profile")
      args.dds_profile = value;
    else if (key == "--devices")
      args.devices = std::stoi(value);
    else if (key == "--window")
      args.window_s = std::stod(value);
    else {
      std::fprintf(stderr, "fleet_probe: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  imupos::dds::LoadQosProfiles(imupos::dds::DefaultQosFile());
  Seen seen;
  StatusListener status_listener(&seen);
  PoseListener pose_listener(&seen);
  {
    imupos::dds::Participant p(args.domain, args.dds_profile, "imupos-fleet-probe");
    fdds::Topic* status =
        p.MakeTopic(imupos::dds::kStatusTopic, new imupos::msg::ServiceStatusPubSubType());
    fdds::Topic* pose = p.MakeTopic(imupos::dds::kPoseTopic, new imupos::msg::PosePubSubType());
    p.MakeReader(status, imupos::dds::kProfileStatusReader, &status_listener,
                 fdds::StatusMask::data_available());
    p.MakeReader(pose, imupos::dds::kProfilePoseReader, &pose_listener,
                 fdds::StatusMask::data_available());
    std::printf("READY\n");
    // Once a second, what the probe sees, to stderr (probe.log): statuses taken per member.
    std::atomic<bool> done{false};
    std::thread census([&] {
      while (!done.load()) {
        std::this_thread::sleep_for(std::chrono::seconds(1));
        std::lock_guard<std::mutex> lock(seen.mutex);
        std::fprintf(stderr, "census %s statuses %llu\n", Count(seen, args, Now()).Text().c_str(),
                     static_cast<unsigned long long>(status_listener.taken()));
      }
    });
    bool all_ok = true;
    std::string line;
    while (std::getline(std::cin, line)) {
      std::istringstream in(line);
      std::string command;
      in >> command;
      if (command == "settle") {
        double s = 0;
        std::size_t members = 0;
        in >> s >> members;
        all_ok = Settle(seen, args, s, members) && all_ok;
      } else if (command == "steady") {
        double s = 0;
        in >> s;
        all_ok = Steady(seen, args, s) && all_ok;
      } else if (command == "stop") {
        std::string victim;
        double s = 0;
        in >> victim >> s;
        all_ok = Takeover(seen, args, victim, s) && all_ok;
      } else if (command == "quit") {
        break;
      }
    }
    done.store(true);
    census.join();
    {
      std::lock_guard<std::mutex> lock(seen.mutex);
      for (const auto& [id, st] : seen.last_status) {
        std::printf(
            "MEMBER %s devices_active=%u fleet_members=%u fleet_buckets_owned=%u "
            "fleet_membership_changes=%llu fleet_devices_adopted=%llu "
            "fleet_devices_handed_off=%llu samples_queue_overflow=%llu\n",
            id.c_str(), st.devices_active, st.fleet_members, st.fleet_buckets_owned,
            static_cast<unsigned long long>(st.fleet_membership_changes),
            static_cast<unsigned long long>(st.fleet_devices_adopted),
            static_cast<unsigned long long>(st.fleet_devices_handed_off),
            static_cast<unsigned long long>(st.samples_queue_overflow));
      }
    }
    std::printf("DONE %s unattributed_poses=%llu\n", all_ok ? "ok" : "FAILED",
                static_cast<unsigned long long>(seen.poses_unattributed));
    return all_ok ? 0 : 1;
  }
}
