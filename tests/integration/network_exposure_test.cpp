// Network exposure through real processes (docs/security.md, "Network exposure"): imupos-service,
// imupos-headset and imupos-listen restricted with --dds-interfaces to one address bind no UDP
// socket on any other and join the discovery group on no other interface, and still exchange
// poses, over shared memory (DDS profile network) and over UDP (network_udp). An address the host
// does not have stops each program at start, naming it.
//
// Each test runs in a network namespace it makes itself (unshare(CLONE_NEWNET), then lo and a
// veth pair, imupos-n0 10.231.3.1/24 and imupos-n1 10.231.3.2/24, no route anywhere): the child
// processes inherit it, so nothing they send can leave this host, and the second address is one
// the restricted processes must leave alone. Needs root; skips, saying so, where the namespace
// cannot be made. Every wait is on an event, bounded.
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "itest_common.hpp"
#include "loopback_guard.hpp"

namespace imupos::itest {
namespace {

using std::chrono::seconds;

constexpr auto kBound = seconds(60);            // a bound on waits for events, never a measurement
constexpr const char* kAllowed = "10.231.3.1";  // on imupos-n0: the one address DDS may use
constexpr const char* kOther = "10.231.3.2";    // on imupos-n1: one it must leave alone
constexpr const char* kDiscoveryGroup = "239.255.0.1";  // Fast DDS's SPDP multicast group

// "10.231.3.1:7410" for each socket.
std::string Describe(const std::vector<testing::UdpSocket>& sockets) {
  std::string text;
  for (const testing::UdpSocket& s : sockets) {
    text += (text.empty() ? "" : ", ") + std::string(s.ipv6 ? "[" : "") + s.address +
            (s.ipv6 ? "]" : "") + ":" + std::to_string(s.port);
  }
  return text.empty() ? "none" : text;
}

// The IPv4 multicast groups joined in this namespace, on any device (lo included).
std::vector<testing::MulticastGroup> GroupsHere() {
  return testing::ParseProcNetIgmp(ReadFile("/proc/self/net/igmp"));
}
bool Joined(const std::vector<testing::MulticastGroup>& groups, const std::string& device) {
  return std::find(groups.begin(), groups.end(),
                   testing::MulticastGroup{device, kDiscoveryGroup}) != groups.end();
}

class NetworkExposureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::string(IMUPOS_ITEST_WORK_DIR) + "/" + info->name();
    ASSERT_EQ(std::system(("rm -rf '" + dir_ + "' && mkdir -p '" + dir_ + "'").c_str()), 0);
    // Drawn on the host's network: the namespace below has none of the host's participants, but
    // shared memory (/dev/shm) is the host's.
    domain_ = PickFreeDomain();
    ASSERT_GE(domain_, 0);
    if (unshare(CLONE_NEWNET) != 0) {
      GTEST_SKIP() << "cannot make a network namespace (unshare(CLONE_NEWNET) needs root): the "
                      "interface allow-list is not checked through processes here";
    }
    const std::string setup =
        "ip link set lo up && ip link add imupos-n0 type veth peer name imupos-n1 && "
        "ip addr add " +
        std::string(kAllowed) + "/24 dev imupos-n0 && ip addr add " + kOther +
        "/24 dev imupos-n1 && ip link set imupos-n0 up && ip link set imupos-n1 up";
    ASSERT_EQ(std::system(setup.c_str()), 0) << "ip could not set up the namespace: " << setup;
  }

  void TearDown() override {
    clients_.clear();
    std::string shm_left;
    EXPECT_TRUE(ShmOfDomainCleanAfterStop(domain_, seconds(10), &shm_left))
        << "shared-memory ports of domain " << domain_ << " left open: " << shm_left;
  }

  std::vector<std::string> Dds(const std::string& profile, const std::string& interfaces) const {
    std::vector<std::string> args = {"--domain", std::to_string(domain_), "--dds-profile", profile};
    if (!interfaces.empty()) args.insert(args.end(), {"--dds-interfaces", interfaces});
    return args;
  }

  ChildProcess& Start(std::vector<std::string> argv, const std::vector<std::string>& dds,
                      const std::string& name) {
    argv.insert(argv.end(), dds.begin(), dds.end());
    clients_.push_back(std::make_unique<ChildProcess>(argv, dir_ + "/" + name + ".log"));
    return *clients_.back();
  }

  ChildProcess& StartService(const std::vector<std::string>& dds) {
    return Start({IMUPOS_SERVICE_EXE, "--service-id", "itest-net"}, dds, "service");
  }

  // The 1 m forward-and-back move of device headset-0 at 10x real time in batches of 10.
  ChildProcess& StartHeadset(const std::vector<std::string>& dds) {
    return Start({IMUPOS_HEADSET_EXE, "--scenario", "forward_back_1m", "--device-id", "headset-0",
                  "--speed", "10", "--batch", "10", "--wait", "60", "--ack-wait", "60"},
                 dds, "headset");
  }

  // The process's UDP sockets once it holds at least `least` (its participant is up).
  std::vector<testing::UdpSocket> SocketsOnceUp(ChildProcess& process, std::size_t least = 3) {
    std::vector<testing::UdpSocket> sockets;
    WaitUntil(
        [&] {
          sockets = testing::UdpSocketsOf(process.pid());
          return sockets.size() >= least || !process.running();
        },
        kBound);
    return sockets;
  }

  // Every socket on the allowed address, or on the discovery group's (a multicast receive
  // socket bound to the group: it takes only datagrams sent to the group, on the interfaces
  // that joined it).
  void ExpectOnlyTheAllowedAddress(const std::string& name,
                                   const std::vector<testing::UdpSocket>& sockets) {
    ASSERT_FALSE(sockets.empty()) << name << ": no UDP socket seen: the check proves nothing";
    for (const testing::UdpSocket& s : sockets) {
      EXPECT_TRUE(!s.ipv6 && (s.address == kAllowed || s.address == kDiscoveryGroup))
          << name << ": a UDP socket on " << s.address << ":" << s.port
          << " (all: " << Describe(sockets) << ")";
    }
    std::cout << name << ": " << sockets.size() << " UDP sockets: " << Describe(sockets) << "\n";
  }

  // Service, listener and headset restricted to kAllowed on `profile`: their sockets, the
  // namespace's discovery group memberships, and the poses the listener got.
  void RunRestricted(const std::string& profile, bool shared_memory) {
    const std::vector<std::string> dds = Dds(profile, kAllowed);
    ChildProcess& service = StartService(dds);
    const std::string status = dir_ + "/listen.tsv";
    ChildProcess& listener =
        Start({IMUPOS_LISTEN_EXE, "--status", status, "--period", "1", "--until-idle", "3"}, dds,
              "listen");
    ChildProcess& headset = StartHeadset(dds);
    ExpectOnlyTheAllowedAddress("imupos-headset", SocketsOnceUp(headset));
    ASSERT_TRUE(headset.running()) << headset.Log();
    ExpectOnlyTheAllowedAddress("imupos-service", SocketsOnceUp(service));
    ExpectOnlyTheAllowedAddress("imupos-listen", SocketsOnceUp(listener));
    const std::vector<testing::MulticastGroup> groups = GroupsHere();
    EXPECT_TRUE(Joined(groups, "imupos-n0")) << "discovery joins the group on the allowed one";
    EXPECT_FALSE(Joined(groups, "imupos-n1")) << "the group is joined on the other interface";
    EXPECT_FALSE(Joined(groups, "lo")) << "the group is joined on loopback";
    // Shared memory is not touched by the list: the network profile maps its segments.
    EXPECT_EQ(!MappedShmFiles(service.pid()).empty(), shared_memory) << service.Log();

    ASSERT_EQ(headset.Wait(seconds(120)), 0) << headset.Log();
    EXPECT_NE(headset.Log().find(", acknowledged"), std::string::npos) << headset.Log();
    // The listener ends by itself 3 s after the last pose (--until-idle) and writes its counts.
    ASSERT_EQ(listener.Wait(kBound), 0) << listener.Log();
    const std::string tsv = ReadFile(status);
    const std::string poses = StatusValue(tsv, "listen.poses.headset-0");
    ASSERT_FALSE(poses.empty()) << "no pose of headset-0 reached the listener:\n" << tsv;
    // 17001 readings, a pose each; under load the listener may lose some (KEEP_LAST), not most.
    EXPECT_GE(std::stoull(poses), 1000u) << tsv;
    std::cout << profile << ": imupos-listen received " << poses << " poses of headset-0\n";
    EXPECT_TRUE(service.running()) << service.Log();
    EXPECT_EQ(service.Stop(), 0) << service.Log();
  }

  std::string dir_;
  int domain_ = -1;
  std::vector<std::unique_ptr<ChildProcess>> clients_;
};

TEST_F(NetworkExposureTest, RestrictedToOneAddressNothingBindsAnotherAndPosesFlowOverSharedMemory) {
  RunRestricted(dds::kDdsProfileNetwork, /*shared_memory=*/true);
}

TEST_F(NetworkExposureTest, RestrictedToOneAddressNothingBindsAnotherAndPosesFlowOverUdp) {
  RunRestricted(dds::kDdsProfileNetworkUdp, /*shared_memory=*/false);
}

// The control: without a list, the same profile in the same namespace binds every interface
// (0.0.0.0) and joins the discovery group on both veth ends, which the checks above would name.
TEST_F(NetworkExposureTest, WithoutAListTheNetworkProfileBindsEveryInterface) {
  ChildProcess& service = StartService(Dds(dds::kDdsProfileNetwork, ""));
  const std::vector<testing::UdpSocket> sockets = SocketsOnceUp(service);
  ASSERT_TRUE(service.running()) << service.Log();
  EXPECT_TRUE(std::any_of(sockets.begin(), sockets.end(), [](const testing::UdpSocket& s) {
    return s.address == "0.0.0.0";
  })) << Describe(sockets);
  ASSERT_TRUE(WaitUntil([] { return Joined(GroupsHere(), "imupos-n1"); }, kBound));
  EXPECT_TRUE(Joined(GroupsHere(), "imupos-n0"));
  std::cout << "unrestricted imupos-service: " << Describe(sockets) << "\n";
  EXPECT_EQ(service.Stop(), 0) << service.Log();
}

// An address no interface of this host has: Fast DDS would drop it without a word (and, with
// none left, bind nowhere useful); each program refuses to start instead, naming it (exit 3, the
// DDS set-up). A malformed list is a usage error (exit 2) naming the entry, and in the
// configuration file an error naming key, value and rule.
TEST_F(NetworkExposureTest, AnAddressThisHostDoesNotHaveStopsEveryProgramNamingIt) {
  const std::vector<std::string> dds = Dds(dds::kDdsProfileNetworkUdp, "10.231.3.9");
  const std::string named = "10.231.3.9 is not an address of an interface of this host";
  ChildProcess& service = StartService(dds);
  EXPECT_EQ(service.Wait(kBound), 3) << service.Log();
  EXPECT_NE(service.Log().find(named), std::string::npos) << service.Log();
  ChildProcess& headset = StartHeadset(dds);
  EXPECT_EQ(headset.Wait(kBound), 3) << headset.Log();
  EXPECT_NE(headset.Log().find(named), std::string::npos) << headset.Log();
  ChildProcess& listener = Start({IMUPOS_LISTEN_EXE}, dds, "listen");
  EXPECT_EQ(listener.Wait(kBound), 3) << listener.Log();
  EXPECT_NE(listener.Log().find(named), std::string::npos) << listener.Log();

  ChildProcess& malformed =
      Start({IMUPOS_HEADSET_EXE}, Dds(dds::kDdsProfileNetworkUdp, "10.231.3"), "malformed");
  EXPECT_EQ(malformed.Wait(kBound), 2) << malformed.Log();
  EXPECT_NE(malformed.Log().find("'10.231.3' is not an IPv4 address"), std::string::npos)
      << malformed.Log();
  const std::string config = dir_ + "/bad.yaml";
  std::ofstream(config) << "service:\n  dds_interfaces: 10.231.3.1, 0.0.0.0\n";
  ChildProcess& bad_config = Start({IMUPOS_SERVICE_EXE, "--config", config}, {}, "bad-config");
  EXPECT_EQ(bad_config.Wait(kBound), 2) << bad_config.Log();
  EXPECT_NE(bad_config.Log().find("service.dds_interfaces = 10.231.3.1, 0.0.0.0: must be IPv4 "
                                  "addresses"),
            std::string::npos)
      << bad_config.Log();
}

}  // namespace
}  // namespace imupos::itest
