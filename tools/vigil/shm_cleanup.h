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
/// Removes the entries not in `before` that no process holds; returns those still held. With an
/// empty `before`, removes every Fast DDS entry no live process holds (what dead sets left).
std::vector<std::string> RemoveLeftovers(const std::set<std::string>& before);

}  // namespace vigil::shm
