// Who serves which device buckets in a fleet (fleet.enabled, docs/scaling.md), as one member sees
// it: the members whose heartbeat is younger than the lease, each bucket owned by the live member
// of highest rendezvous score, and the buckets this member serves: those it owns, and for
// handoff_ns those it just lost (the new owner reads before the old one stops). Until settle_ns
// after its start a member serves nothing: it first hears who is there, so that a member joining
// a running fleet does not serve every device for a moment. Pure: no DDS, no clock (every time is
// passed in), no threads. Settled also needs every member named in a heard heartbeat's view to be
// heard itself (discovery may bring the members one by one), and at least one member heard, or
// three times settle_ns to pass (the first member of a fleet serves alone after that).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "imupos/dds/fleet.hpp"

namespace imupos::runtime {

struct FleetMembershipConfig {
  std::string self;   // this member's service id
  std::string fleet;  // fleet.name
  std::uint32_t buckets = 64;
  std::int64_t lease_ns = 0;
  std::int64_t handoff_ns = 0;
  std::int64_t settle_ns = 0;  // after start, before serving anything
};

// One heartbeat as received.
struct FleetHeartbeat {
  std::string service_id;
  std::string fleet;
  std::uint32_t buckets = 0;
  bool leaving = false;
  std::vector<std::string> view;  // the members it counts alive
};

class FleetMembership {
 public:
  FleetMembership(FleetMembershipConfig config, std::int64_t start_ns);

  // A heartbeat at now_ns. Those of another fleet, of this member's own id, or announcing
  // another bucket count are ignored (the last is counted in mismatched()).
  void OnHeartbeat(const FleetHeartbeat& heartbeat, std::int64_t now_ns);
  // This member stops: it owns nothing from now on (the others take its buckets when they see
  // its heartbeat say so), serves what it owned until HandedOver(), and nothing handoff_ns later.
  void Leave(std::int64_t now_ns);

  // Expires members and recomputes the shares at now_ns; true when the buckets served changed.
  bool Update(std::int64_t now_ns);

  const dds::BucketSet& owned() const noexcept { return owned_; }
  const dds::BucketSet& serving() const noexcept { return serving_; }
  // Buckets gained by a change of the membership after the first share (not at the start).
  const dds::BucketSet& adopted() const noexcept { return adopted_; }
  // The live members, this one included unless leaving, sorted.
  const std::vector<std::string>& members() const noexcept { return members_; }
  std::uint64_t changes() const noexcept { return changes_; }
  std::uint64_t mismatched() const noexcept { return mismatched_; }
  bool settled() const noexcept { return settled_; }
  // Leaving, and every live peer's last heartbeat no longer counts this member: they have taken
  // its buckets over (each sets its filter before it announces its view).
  bool HandedOver() const;
  bool leaving() const noexcept { return leaving_; }

 private:
  struct Peer {
    std::int64_t last_ns = 0;
    bool leaving = false;
    bool counts_self = false;  // its view lists this member
  };

  const FleetMembershipConfig config_;
  const std::int64_t start_ns_;
  std::map<std::string, Peer> peers_;
  std::map<std::string, std::int64_t> named_;       // members named in heard views -> when last
  std::map<std::uint32_t, std::int64_t> draining_;  // bucket lost -> served until then
  std::vector<std::string> members_;
  dds::BucketSet owned_;
  dds::BucketSet serving_;
  dds::BucketSet adopted_;
  dds::BucketSet left_owned_;  // owned when Leave was called
  bool settled_ = false;
  bool leaving_ = false;
  std::int64_t leave_ns_ = 0;
  std::uint64_t changes_ = 0;
  std::uint64_t mismatched_ = 0;
};

}  // namespace imupos::runtime
