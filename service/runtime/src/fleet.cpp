#include "fleet.hpp"

#include <pthread.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <sstream>

#include "clock.hpp"
#include "imupos/core/conventions.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/runtime/log.hpp"

namespace imupos::runtime {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// How often the fleet thread looks at the heartbeats and the lease: a small part of the
// takeover time, and negligible work (a few members, a few hundred buckets).
constexpr std::int64_t kTickNs = 20'000'000;

FleetMembershipConfig MembershipConfigOf(const config::FleetConfig& fleet,
                                         const std::string& service_id) {
  FleetMembershipConfig c;
  c.self = service_id.substr(0, 31);
  c.fleet = fleet.name;
  c.buckets = static_cast<std::uint32_t>(fleet.buckets);
  c.lease_ns = core::SToNs(fleet.lease_s);
  c.handoff_ns = core::SToNs(fleet.handoff_s);
  // One lease to hear the members already there before taking a share.
  c.settle_ns = core::SToNs(fleet.lease_s);
  return c;
}

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

void FleetShare::Publish(const FleetMembership& membership) noexcept {
  members_.store(static_cast<std::uint32_t>(membership.members().size()),
                 std::memory_order_relaxed);
  owned_.store(static_cast<std::uint32_t>(membership.owned().Count()), std::memory_order_relaxed);
  changes_.store(membership.changes(), std::memory_order_relaxed);
  Store(&adopted_, membership.adopted());
  Store(&serving_, membership.serving());
  version_.fetch_add(1, std::memory_order_release);
}

Fleet::Fleet(const config::FleetConfig& config, const std::string& service_id,
             dds::Participant* participant, fdds::Topic* imu, fdds::Topic* batch)
    : config_(config),
      service_id_(service_id.substr(0, 31)),
      participant_(participant->get()),
      share_(static_cast<std::uint32_t>(config.buckets)),
      membership_(MembershipConfigOf(config, service_id), SteadyNs()) {
  if (participant_->register_content_filter_factory(dds::kFleetFilterClass, &factory_) !=
      ReturnCode_t::RETCODE_OK) {
    throw dds::DdsError("fleet: cannot register the content filter class " +
                        std::string(dds::kFleetFilterClass));
  }
  const std::vector<std::string> nothing =
      dds::FleetFilterParameters(dds::BucketSet(), static_cast<std::uint32_t>(config_.buckets));
  imu_cft_ = participant_->create_contentfilteredtopic(std::string(dds::kImuTopic) + "/fleet", imu,
                                                       dds::kFleetFilterExpression, nothing,
                                                       dds::kFleetFilterClass);
  batch_cft_ = participant_->create_contentfilteredtopic(
      std::string(dds::kImuBatchTopic) + "/fleet", batch, dds::kFleetFilterExpression, nothing,
      dds::kFleetFilterClass);
  if (imu_cft_ == nullptr || batch_cft_ == nullptr) {
    throw dds::DdsError("fleet: cannot create the content-filtered input topics");
  }
  fdds::Topic* topic = participant->MakeTopic(dds::kFleetTopic, new msg::FleetMemberPubSubType());
  writer_ = participant->MakeWriter(topic, dds::kProfileFleetWriter);
  reader_ = participant->MakeReader(topic, dds::kProfileFleetReader);
  heartbeat_.service_id(service_id_);
  heartbeat_.fleet(config_.name);
  heartbeat_.buckets(static_cast<std::uint32_t>(config_.buckets));
  Log(LogLevel::kInfo,
      "fleet %s: member %s, %d buckets, heartbeat every %g s, lease %g s, hand-off %g s; "
      "serving nothing until the members are heard (%g s)",
      config_.name.c_str(), service_id_.c_str(), config_.buckets, config_.heartbeat_period_s,
      config_.lease_s, config_.handoff_s, config_.lease_s);
}

Fleet::~Fleet() { Stop(); }

void Fleet::Start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
}

void Fleet::Leave() {
  if (!thread_.joinable()) return;
  const auto limit = std::chrono::steady_clock::now() +
                     std::chrono::nanoseconds(core::SToNs(config_.lease_s + 2 * config_.handoff_s));
  std::unique_lock<std::mutex> lock(mutex_);
  membership_.Leave(SteadyNs());
  next_heartbeat_ns_ = 0;  // at the next tick
  const bool done = wake_.wait_until(lock, limit, [this] { return membership_.HandedOver(); });
  // Then the hand-off time, until the share serves nothing and the worker has let go of all.
  wake_.wait_until(lock, limit, [this] {
    return share_.ServesNothing() && share_.acknowledged() >= share_.version();
  });
  Log(done ? LogLevel::kInfo : LogLevel::kWarn,
      done ? "fleet %s: left; the other members serve this member's devices now"
           : "fleet %s: left without every member confirming within %g s",
      config_.name.c_str(), config_.lease_s + config_.handoff_s);
}

void Fleet::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Fleet::Run() {
  pthread_setname_np(pthread_self(), "imupos-fleet");
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    Tick(SteadyNs());
    wake_.notify_all();
    // Woken by Stop; Leave's conditions (the worker's acknowledgement too) are looked at every
    // tick.
    wake_.wait_for(lock, std::chrono::nanoseconds(kTickNs), [this] { return stop_; });
  }
}

void Fleet::Tick(std::int64_t now_ns) {
  TakeHeartbeats(now_ns);
  const std::vector<std::string> before = membership_.members();
  if (membership_.Update(now_ns)) Apply();
  if (membership_.members() != before) share_.Publish(membership_);
  if (now_ns >= next_heartbeat_ns_) {
    SendHeartbeat();
    next_heartbeat_ns_ = now_ns + core::SToNs(config_.heartbeat_period_s);
  }
}

void Fleet::TakeHeartbeats(std::int64_t now_ns) {
  fdds::SampleInfo info;
  while (reader_->take_next_sample(&received_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    FleetHeartbeat heartbeat;
    heartbeat.service_id = received_.service_id().to_string();
    heartbeat.fleet = received_.fleet().to_string();
    heartbeat.buckets = received_.buckets();
    heartbeat.leaving = received_.leaving();
    for (const auto& name : received_.view()) heartbeat.view.push_back(name.to_string());
    const std::uint64_t mismatched = membership_.mismatched();
    membership_.OnHeartbeat(heartbeat, now_ns);
    if (membership_.mismatched() != mismatched && (mismatched % 100) == 0) {
      Log(LogLevel::kWarn,
          "fleet %s: member %s announces %u buckets, this one %d: left out (fleet.buckets must "
          "be the same on every member)",
          config_.name.c_str(), heartbeat.service_id.c_str(), heartbeat.buckets, config_.buckets);
    }
  }
}

// The filters first, then the worker: it releases what it no longer serves, and a reading of a
// bucket just gained is not refused by a stale mask.
void Fleet::Apply() {
  const std::vector<std::string> parameter = dds::FleetFilterParameters(
      membership_.serving(), static_cast<std::uint32_t>(config_.buckets));
  for (fdds::ContentFilteredTopic* cft : {imu_cft_, batch_cft_}) {
    if (cft->set_expression_parameters(parameter) != ReturnCode_t::RETCODE_OK) {
      Log(LogLevel::kError, "fleet %s: the filter of %s refused its new buckets",
          config_.name.c_str(), cft->get_name().c_str());
    }
  }
  share_.Publish(membership_);
  Log(LogLevel::kInfo, "fleet %s: %zu members (%s): owning %zu and serving %zu of %d buckets",
      config_.name.c_str(), membership_.members().size(), Joined(membership_.members()).c_str(),
      membership_.owned().Count(), membership_.serving().Count(), config_.buckets);
}

void Fleet::SendHeartbeat() {
  heartbeat_.leaving(membership_.leaving());
  heartbeat_.buckets_owned(static_cast<std::uint32_t>(membership_.owned().Count()));
  auto& view = heartbeat_.view();
  view.clear();
  for (const std::string& name : membership_.members()) view.emplace_back(name);
  writer_->write(&heartbeat_);  // a lost heartbeat is one of two per lease
}

}  // namespace imupos::runtime
