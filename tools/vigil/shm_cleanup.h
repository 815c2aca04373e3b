#pragma once
/// \file
/// What a process set leaves in /dev/shm. Fast DDS's shared-memory transport creates segments,
/// port files and semaphores there (`fastrtps_*`, `sem.fastrtps_*`, `fast_datasharing_*`); a
/// process that exits cleanly removes its own, a SIGKILLed one cannot, and `fastdds shm clean`
/// removes only the lock-guarded ones. `vigil launch` snapshots the directory before the set
/// starts and, once every process of the set has exited, removes the entries created since that
/// no live process still maps or holds open (another set on the host keeps its own).

#include <set>
#include <string>
#include <vector>

namespace vigil::shm {

/// Fast DDS's entries in /dev/shm now.
std::set<std::string> Snapshot();
/// Removes the entries not in `before`, older than `min_age` seconds, that no process holds;
/// returns those it kept. With an empty `before`, every Fast DDS entry that is old and unheld (what
/// dead sets left). The age spares a set starting beside this one: its newest files may not be
/// mapped yet. `ignore_self`: what this process still maps counts as unheld (the launcher, once its
/// participant has left the domain: Fast DDS 2.9.1 keeps a segment of it mapped until the process
/// exits, and nobody would remove it after that).
std::vector<std::string> RemoveLeftovers(const std::set<std::string>& before, double min_age,
                                         bool ignore_self = false);
/// Removes the shared-memory port files of DDS domain `domain` (ports 7400 + 250 domain ...
/// + 249, the RTPS default mapping) that no process holds, whatever their age; returns how many.
/// A participant outside the set (an external agent, a test's) maps the set's ports while it
/// sends to them, so they outlive a set that failed to start; a new set on the same ports was
/// then never discovered, not even by its own world. The processes (but this one) that hold some
/// of those files go to `holders` when given: a participant already on the domain.
int RemoveDomainPorts(int domain, std::set<int>* holders = nullptr);

}  // namespace vigil::shm
