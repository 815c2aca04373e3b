#include "tools/vigil/shm_cleanup.h"

#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>

#include <unistd.h>

namespace vigil::shm {

namespace {
namespace fs = std::filesystem;
const char* kDir = "/dev/shm";

bool IsFastDds(const std::string& name) {
  for (const char* prefix :
       {"fastrtps_", "sem.fastrtps_", "fast_datasharing_", "sem.fast_datasharing_"})
    if (name.rfind(prefix, 0) == 0) return true;
  return false;
}

// Every /dev/shm path some live process (but this one when `ignore_self`) maps or holds open, with
// the processes that do.
std::map<std::string, std::set<int>> InUse(bool ignore_self) {
  const std::string self = std::to_string(getpid());
  std::map<std::string, std::set<int>> used;
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (ignore_self && pid == self) continue;
    std::ifstream maps(proc.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos)
        used[fs::path(line.substr(at)).filename().string()].insert(std::stoi(pid));
    }
    std::error_code ec2;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", ec2)) {
      std::error_code ec3;
      const auto target = fs::read_symlink(fd.path(), ec3).string();
      if (!ec3 && target.rfind("/dev/shm/", 0) == 0)
        used[fs::path(target).filename().string()].insert(std::stoi(pid));
    }
  }
  return used;
}
}  // namespace

std::set<std::string> Snapshot() {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kDir, ec)) {
    const auto n = e.path().filename().string();
    if (IsFastDds(n)) names.insert(n);
  }
  return names;
}

std::vector<std::string> RemoveLeftovers(const std::set<std::string>& before, double min_age,
                                         bool ignore_self) {
  const auto used = InUse(ignore_self);
  std::vector<std::string> held;
  const auto now = fs::file_time_type::clock::now();
  for (const auto& n : Snapshot()) {
    if (before.count(n)) continue;
    std::error_code age_ec;
    const auto written = fs::last_write_time(fs::path(kDir) / n, age_ec);
    const bool young = !age_ec && std::chrono::duration<double>(now - written).count() < min_age;
    if (used.count(n) || young) {
      held.push_back(n);
      continue;
    }
    std::error_code ec;
    fs::remove(fs::path(kDir) / n, ec);
  }
  return held;
}

int RemoveDomainPorts(int domain, std::set<int>* holders) {
  const int first = 7400 + 250 * domain;
  const auto used = InUse(true);
  int removed = 0;
  for (const auto& n : Snapshot()) {
    // "fastrtps_port<N>", "fastrtps_port<N>_el", "sem.fastrtps_port<N>_mutex", ...
    const auto at = n.find("fastrtps_port");
    if (at != 0 && n.rfind("sem.fastrtps_port", 0) != 0) continue;
    const std::size_t digits = n.find("port") + 4;
    std::size_t end = digits;
    while (end < n.size() && std::isdigit(static_cast<unsigned char>(n[end]))) ++end;
    if (end == digits || (end < n.size() && n[end] != '_')) continue;
    const int port = std::stoi(n.substr(digits, end - digits));
    if (port < first || port >= first + 250) continue;
    if (const auto u = used.find(n); u != used.end()) {
      if (holders != nullptr) holders->insert(u->second.begin(), u->second.end());
      continue;
    }
    std::error_code ec;
    if (fs::remove(fs::path(kDir) / n, ec)) ++removed;
  }
  return removed;
}

}  // namespace vigil::shm
