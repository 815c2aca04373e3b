#include "tools/vigil/launch_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "services/dds/dds_process.h"
#include "sim/lockstep.h"
#include "tools/common/cli.h"

namespace vigil::cmd {

std::string ExeDir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "." : p.parent_path().string();
}

std::string CommandLine(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (!last.empty()) return last;
  // A process that could not even write its log: say so, and whether the disk is full.
  struct statvfs fs {};
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const bool full = ::statvfs(dir.c_str(), &fs) == 0 && fs.f_bavail == 0;
  return full ? "(its log is empty: the file system holding " + dir + " is full)"
              : "(its log is empty)";
}

namespace {

// The text of a small /proc file in one read (its counters are consistent within one read).
std::string ReadProcFile(const std::string& path) {
  std::string text;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return text;
  char buf[4096];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  ::close(fd);
  if (n > 0) text.assign(buf, static_cast<std::size_t>(n));
  return text;
}

// utime + stime of a whole process (every thread), in seconds; 0 when it is gone.
double CpuSecondsOf(pid_t pid) {
  const std::string text = ReadProcFile("/proc/" + std::to_string(pid) + "/stat");
  const auto close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  // Fields 14 and 15 (1-based, proc(5)); field 3 starts two characters after the ')'.
  const char* at = text.c_str() + close + 2;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && *at != '\0'; ++i) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(at, &end, 10);
    if (i == 14) utime = v;
    if (i == 15) stime = v;
    at = end != at ? end : std::strchr(at, ' ');  // a non-numeric field (the state letter)
    if (at == nullptr) break;
    while (*at == ' ') ++at;
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The number after `key` in a /proc status text, or -1.
long long StatusField(const std::string& text, const char* key) {
  const auto at = text.find(key);
  if (at == std::string::npos) return -1;
  return std::strtoll(text.c_str() + at + std::strlen(key), nullptr, 10);
}

// Context switches of every thread of a process (/proc/PID/task/TID/status).
// The last counts read of every thread (by process and thread id) and of every process's CPU:
// /proc counts switches per thread, and a thread that ended (Fast DDS starts and ends some) or a
// process that exited takes its counts with it, so what was last read of it stays counted.
struct Seen {
  std::map<std::pair<pid_t, std::string>, std::pair<std::uint64_t, std::uint64_t>> threads;
  std::map<pid_t, double> cpu;
};
Seen& SeenCounts() {
  static Seen seen;
  return seen;
}

void ReadSwitchesOf(pid_t pid) {
  std::error_code ec;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    const std::string text = ReadProcFile((task.path() / "status").string());
    const long long voluntary = StatusField(text, "\nvoluntary_ctxt_switches:");
    const long long involuntary = StatusField(text, "\nnonvoluntary_ctxt_switches:");
    const bool read = voluntary >= 0 && involuntary >= 0;
    if (read)
      SeenCounts().threads[{pid, task.path().filename().string()}] = {
          static_cast<std::uint64_t>(voluntary), static_cast<std::uint64_t>(involuntary)};
  }
}

}  // namespace

ProcessCost CostOf(const std::vector<LaunchChild>& children) {
  Seen& seen = SeenCounts();
  std::set<pid_t> pids;
  for (const auto& c : children) {
    if (c.pid <= 0) continue;
    pids.insert(c.pid);
    if (!c.running) continue;
    const double cpu = CpuSecondsOf(c.pid);
    if (cpu > 0) seen.cpu[c.pid] = cpu;
    ReadSwitchesOf(c.pid);
  }
  ProcessCost cost;
  for (const auto& [pid, cpu] : seen.cpu)
    if (pids.count(pid)) cost.cpu_seconds += cpu;
  for (const auto& [key, counts] : seen.threads)
    if (pids.count(key.first)) {
      cost.voluntary += counts.first;
      cost.context_switches += counts.first + counts.second;
    }
  return cost;
}

std::string EndReasonInLog(const std::string& path) {
  std::ifstream in(path);
  std::string line, reason;
  while (std::getline(in, line)) {
    const auto at = line.find(ddsbus::kRunEndedNote);
    if (at == std::string::npos) continue;
    const auto colon = line.find(": ", at);
    if (colon != std::string::npos) reason = line.substr(colon + 2);
  }
  return reason;
}

std::string Describe(const LaunchChild& c) {
  if (WIFSIGNALED(c.status)) return "killed by signal " + std::to_string(WTERMSIG(c.status));
  return "exit code " + std::to_string(WEXITSTATUS(c.status));
}

void Spawn(LaunchChild& c, bool append_log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);  // the terminal's Ctrl-C reaches `vigil launch` only; it stops the set in order
    const int fd =
        ::open(c.log.c_str(), O_WRONLY | O_CREAT | (append_log ? O_APPEND : O_TRUNC), 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    // Fast DDS reads the permissions' validity (UTC) as local time: the processes run in UTC.
    setenv("TZ", "UTC", 1);
    std::vector<char*> argv;
    for (auto& a : c.argv) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::fprintf(stderr,
                 "cannot execute %s: %s (build the process executables: bash deploy/build.sh)\n",
                 argv[0], std::strerror(errno));
    _exit(127);
  }
  c.pid = pid;
  c.running = true;
  c.expected_exit = false;
  c.stopped = false;
}

// The command line of a process that takes up its place in a running set.
std::vector<std::string> RejoinArgv(const LaunchChild& c) {
  auto argv = c.argv;
  if (c.role == sim::Role::kLogger) argv.insert(argv.end(), {"--resume", "1"});
  if (c.role == sim::Role::kAgent || c.role == sim::Role::kSensor)
    argv.insert(argv.end(), {"--join", "1"});
  return argv;
}

LaunchChild OwnDiscoveryServer(int port, const std::string& log) {
  LaunchChild c;
  c.name = "discovery server";
  c.log = log;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path == nullptr ? "/usr/bin" : path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string exe = dir + "/fast-discovery-server";
    if (::access(exe.c_str(), X_OK) == 0) {
      c.argv = {exe, "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port)};
      return c;
    }
  }
  throw cli::UsageError(
      "this set needs a Discovery Server and fast-discovery-server is not installed (apt-get "
      "install fastdds-tools, or run bash deploy/setup.sh)");
}

bool WaitForLogLine(const std::string& log, const std::string& text, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
      if (line.find(text) != std::string::npos) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

bool WaitForDiscoveryServer(const std::string& log, double seconds) {
  return WaitForLogLine(log, "Server is running", seconds);
}

std::string NewRunId() {
  char host[64] = {0};
  gethostname(host, sizeof host - 1);
  std::string ns = std::to_string(sim::WallNanos());
  ns.insert(0, ns.size() < 19 ? 19 - ns.size() : 0, '0');
  return ns + "-" + host + "-" + std::to_string(getpid());
}

std::vector<std::string> ParsePeers(const std::string& text) {
  std::vector<std::string> peers;
  std::size_t from = 0;
  while (!text.empty() && from <= text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    const std::string peer = text.substr(from, comma - from);
    from = comma + 1;
    in_addr addr{};
    if (inet_pton(AF_INET, peer.c_str(), &addr) != 1)
      throw cli::UsageError("--peers: '" + peer + "' is no IPv4 address (expected e.g. 10.0.0.2)");
    peers.push_back(peer);
  }
  return peers;
}

std::vector<sim::ProcessSpec> SelectParticipants(const std::vector<sim::ProcessSpec>& plan,
                                                 const std::string& only) {
  if (only.empty()) return plan;
  std::vector<bool> picked(plan.size(), false);
  std::size_t from = 0;
  while (from <= only.size()) {
    const std::size_t comma = std::min(only.find(',', from), only.size());
    const std::string entry = only.substr(from, comma - from);
    from = comma + 1;
    bool any = false;
    for (std::size_t i = 0; i < plan.size(); ++i)
      if (plan[i].name == entry || sim::RoleName(plan[i].role) == entry) picked[i] = any = true;
    if (!any) {
      std::string names;
      for (const auto& p : plan) names += (names.empty() ? "" : ", ") + p.name;
      throw cli::UsageError("--only: '" + entry +
                            "' is no participant or role of this run (its participants: " + names +
                            ")");
    }
  }
  std::vector<sim::ProcessSpec> out;
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (picked[i]) out.push_back(plan[i]);
  return out;
}

}  // namespace vigil::cmd
