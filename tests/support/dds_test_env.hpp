// What every test and benchmark that starts DDS participants shares: the DDS profile they run on
// and a DDS domain of their own. Linked by tests/integration and bench/ (no DDS library needed).
#pragma once

#include <string>
#include <vector>

namespace imupos::testing {

// The DDS profile (imupos::dds::kDdsProfile*) every participant of a test or benchmark uses:
// IMUPOS_DDS_PROFILE when set (the variable scripts/lib/dds.sh honours), else "loopback", so
// that nothing a test starts sends a packet off this host. Give it to every process started
// (--dds-profile, service.dds_profile) and to every Participant made in the test itself.
std::string TestDdsProfile();

// The first port of DDS domain d's RTPS range (7400 + 250 d); the range holds 250 ports.
int FirstPortOfDomain(int domain_id);
// Fast DDS shared-memory port files (/dev/shm/fastrtps_port<P>, with their _el and sem. locks)
// whose port P is in the domain's range.
std::vector<std::string> ShmPortFilesOfDomain(int domain_id);
// Whether a participant on this host uses the domain now: a shared-memory port file of it, or a
// UDP port of its range bound (from /proc/net/udp and udp6; loopback participants bind their
// unicast ports only, network ones the multicast ports too).
bool DomainInUse(int domain_id);
// A domain in [20, 230] not in use and never handed out before by this process, drawn at random
// so that concurrent runs (other build trees, CI) and other DDS programs on this host do not
// meet. -1 when none is found.
int PickFreeDomain();

}  // namespace imupos::testing
