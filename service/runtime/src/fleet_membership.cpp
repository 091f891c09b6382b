#include "imupos/runtime/fleet_membership.hpp"

#include <algorithm>
#include <utility>

namespace imupos::runtime {

FleetMembership::FleetMembership(FleetMembershipConfig config, std::int64_t start_ns)
    : config_(std::move(config)), start_ns_(start_ns) {}

void FleetMembership::OnHeartbeat(const FleetHeartbeat& heartbeat, std::int64_t now_ns) {
  if (heartbeat.fleet != config_.fleet || heartbeat.service_id == config_.self) return;
  if (heartbeat.buckets != config_.buckets) {
    ++mismatched_;
    return;
  }
  Peer& peer = peers_[heartbeat.service_id];
  peer.last_ns = now_ns;
  peer.leaving = heartbeat.leaving;
  for (const std::string& name : heartbeat.view) named_[name] = now_ns;
  peer.counts_self =
      std::find(heartbeat.view.begin(), heartbeat.view.end(), config_.self) != heartbeat.view.end();
}

bool FleetMembership::HandedOver() const {
  if (!leaving_) return false;
  for (const auto& [id, peer] : peers_) {
    if (!peer.leaving && peer.counts_self) return false;
  }
  return true;
}

void FleetMembership::Leave(std::int64_t now_ns) {
  if (leaving_) return;
  leaving_ = true;
  leave_ns_ = now_ns;
  left_owned_ = owned_;
}

bool FleetMembership::Update(std::int64_t now_ns) {
  for (auto it = peers_.begin(); it != peers_.end();) {
    it = now_ns - it->second.last_ns > config_.lease_ns ? peers_.erase(it) : std::next(it);
  }
  std::vector<std::string> members;
  if (!leaving_) members.push_back(config_.self);
  for (const auto& [id, peer] : peers_) {
    if (!peer.leaving) members.push_back(id);
  }
  std::sort(members.begin(), members.end());
  members_ = std::move(members);

  const dds::BucketSet before_serving = serving_;
  if (!settled_) {
    const std::int64_t waited_ns = now_ns - start_ns_;
    // Nobody heard yet: discovery may take longer than one settle time.
    bool all_heard = !peers_.empty();
    for (const auto& [name, at] : named_) {
      const bool live_name = now_ns - at <= config_.lease_ns;
      if (live_name && name != config_.self && peers_.count(name) == 0) all_heard = false;
    }
    if (waited_ns < config_.settle_ns || (!all_heard && waited_ns < 3 * config_.settle_ns)) {
      return false;
    }
  }
  const dds::BucketSet owned = dds::OwnedBuckets(members_, config_.self, config_.buckets);
  if (owned != owned_ || !settled_) {
    for (std::uint32_t b = 0; b < config_.buckets; ++b) {
      if (owned_.Has(b) && !owned.Has(b)) draining_[b] = now_ns + config_.handoff_ns;
      if (owned.Has(b)) {
        draining_.erase(b);
        if (settled_ && !owned_.Has(b)) adopted_.Set(b);
      }
    }
    if (settled_) ++changes_;
    owned_ = owned;
    settled_ = true;
  }
  // Leaving: what it owned stays served until the others count it out, and hand-off time more.
  if (leaving_ && !HandedOver()) {
    for (std::uint32_t b = 0; b < config_.buckets; ++b) {
      if (left_owned_.Has(b)) draining_[b] = now_ns + config_.handoff_ns;
    }
  }
  dds::BucketSet serving = owned_;
  for (auto it = draining_.begin(); it != draining_.end();) {
    if (now_ns >= it->second) {
      it = draining_.erase(it);
    } else {
      serving.Set(it->first);
      ++it;
    }
  }
  serving_ = serving;
  return serving_ != before_serving;
}

}  // namespace imupos::runtime
