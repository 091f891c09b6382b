// What every test and benchmark that starts DDS participants shares: the DDS profile they run on
// and a DDS domain of their own. Linked by tests/integration and bench/ (no DDS library needed).
#pragma once

#include <chrono>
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
// Of those, the orphans: port files with no "_el" lock beside them, and their sem. mutexes. A
// listener keeps its port's lock for as long as it lives and removes all three when it closes;
// a port without one was re-created by a sender that wrote to it after its owner had gone (Fast
// DDS opens a port to send, creating it when it is missing), and stays when that sender stops.
// A process that did not close its participant leaves the lock (a zombie), never an orphan.
std::vector<std::string> OrphanShmPortFilesOfDomain(int domain_id);
// After every process a test started on the domain has stopped: true once none of the domain's
// ports has an owner left (waiting up to bound for the last ones to close); the orphans the
// senders left are then removed, and how many is printed. False when an owned port stays (a
// process left its participant open): the domain's files are listed in *left.
bool ShmOfDomainCleanAfterStop(int domain_id, std::chrono::milliseconds bound, std::string* left);
// Whether a participant on this host uses the domain now: a shared-memory port file of it, or a
// UDP port of its range bound (from /proc/net/udp and udp6; loopback participants bind their
// unicast ports only, network ones the multicast ports too).
bool DomainInUse(int domain_id);
// A domain in [20, 230] not in use and never handed out before by this process, drawn at random
// so that concurrent runs (other build trees, CI) and other DDS programs on this host do not
// meet. -1 when none is found.
int PickFreeDomain();

}  // namespace imupos::testing
