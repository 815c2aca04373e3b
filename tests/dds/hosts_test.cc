// A set spread over three hosts, built as Linux network namespaces on this machine
// (deploy/netns_hosts.sh): the world, planner and logger on host 1, the sensors on host 2, the
// agents on host 3, one `vigil launch --only` per host, UDP between hosts and shared memory only
// within one (each host has its own /dev/shm). The recording must equal the in-process run's.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <iostream>
#include <string>

#include "tests/dds/set_support.h"
#include "tests/support/test_support.h"

namespace vigil::test {
namespace {

const char* const kMissionTime = "30";

/// Three hosts for the life of a test; `ok()` false when namespaces cannot be made here.
class Hosts {
 public:
  explicit Hosts(const ScratchDir& dir)
      : dir_(dir), prefix_("vg" + std::to_string(getpid() % 100000)) {
    ok_ = RunShell(Script() + " up " + prefix_ + " 3 2>&1").exit_code == 0;
    if (!ok_) Down();
  }
  ~Hosts() { Down(); }
  Hosts(const Hosts&) = delete;
  Hosts& operator=(const Hosts&) = delete;
  bool ok() const { return ok_; }
  /// `command` run on host `i` (1..3), with that host's own /dev/shm.
  std::string On(int i, const std::string& command) const {
    return Script() + " run " + prefix_ + " " + std::to_string(i) + " " +
           dir_.File("shm" + std::to_string(i)) + " " + command;
  }
  static std::string Address(int i) { return "10.231.0." + std::to_string(i); }

 private:
  static std::string Script() { return SourcePath("deploy/netns_hosts.sh"); }
  void Down() const { RunShell(Script() + " down " + prefix_ + " 3 > /dev/null 2>&1"); }
  const ScratchDir& dir_;
  std::string prefix_;
  bool ok_ = false;
};

std::string LaunchOn(const Hosts& hosts, const ScratchDir& dir, int host, const std::string& only,
                     int domain, const std::string& discovery) {
  const std::string out = dir.File("h" + std::to_string(host));
  return "( " +
         hosts.On(host, test::VigilCli() + " launch " + SourcePath(kScenario) + " --domain " +
                            std::to_string(domain) + " --only " + only + " --mission-time " +
                            kMissionTime + " --discovery-timeout 90" + " --profile " +
                            SourcePath("deploy/profiles/vigil-hosts.xml") + " " + discovery +
                            " --out " + out) +
         " > " + out + ".out 2> " + out + ".err; echo $? > " + out + ".rc )";
}

// Runs the three parts at once and checks what they did; `discovery` (and the security options)
// are what every host's launcher is given.
void RunOnThreeHosts(const ScratchDir& dir, const Hosts& hosts, int domain,
                     const std::string& discovery) {
  // A secure start-up over three hosts is tried three times: Fast DDS 2.9.1 leaves a pair of
  // participants unauthenticated now and then, and the start now waits for every pair a member
  // needs (docs/protocol.md, matching by participant), where it once let a count stand in.
  const int attempts = discovery.find("--secure") != std::string::npos ? 3 : 2;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const auto r = RunShell(LaunchOn(hosts, dir, 1, "world,planner,logger", domain, discovery) +
                            " & " + LaunchOn(hosts, dir, 2, "sensor", domain, discovery) + " & " +
                            LaunchOn(hosts, dir, 3, "agent", domain, discovery) + " & wait");
    ASSERT_EQ(r.exit_code, 0);
    const auto err = ReadTextFile(dir.File("h1.err"));
    if (attempt + 1 < attempts && StartupFailed(err)) {
      std::cerr << "the start-up over three hosts failed; retrying:\n" << err << "\n";
      continue;
    }
    break;
  }
  for (int h = 1; h <= 3; ++h) {
    const std::string base = dir.File("h" + std::to_string(h));
    EXPECT_EQ(ReadTextFile(base + ".rc"), "0\n") << "host " << h << ":\n"
                                                 << ReadTextFile(base + ".err");
  }
  const std::string h1 = ReadTextFile(dir.File("h1.out"));
  for (const char* key : {"wall time:", "lock-step loop:"}) {
    const auto at = h1.find(key);
    if (at != std::string::npos)
      std::cout << "three hosts: " << h1.substr(at, h1.find('\n', at) - at) << "\n";
  }
  EXPECT_NE(ReadTextFile(dir.File("h2.err")).find("with the world on another host"),
            std::string::npos);
  EXPECT_NE(ReadTextFile(dir.File("h2.out")).find("recording: written by the logger on its host"),
            std::string::npos);

  EXPECT_TRUE(
      EqualsInProcessRun(dir.File("h1/run.vrec"), kScenario, {"--mission-time", kMissionTime}));
}

TEST(SeveralHosts, APlainSetOverUdpWithTheDiscoveryServerRecordsTheInProcessRun) {
  ScratchDir dir("dds-hosts");
  Hosts hosts(dir);
  if (!hosts.ok()) GTEST_SKIP() << "skipped: needs CAP_NET_ADMIN (ip netns add failed)";
  const std::string server = Hosts::Address(1) + ":11811";
  const auto ds =
      RunShell(hosts.On(1, "fast-discovery-server -i 0 -l " + Hosts::Address(1) + " -p 11811") +
               " > " + dir.File("ds.log") + " 2>&1 & echo $!");
  RunOnThreeHosts(dir, hosts, 150, "--insecure --discovery-server " + server);
  kill(std::stoi(ds.out), SIGKILL);
}

// Debian's Fast DDS 2.9.1 aborts a secure participant that uses a Discovery Server (an assertion
// in SecurityManager::encode_rtps_message; docs/hosts.md): a secure set finds its hosts through
// their addresses as initial peers.
TEST(SeveralHosts, ASecureSetOverUdpWithInitialPeersRecordsTheInProcessRun) {
  ScratchDir dir("dds-hosts-secure");
  Hosts hosts(dir);
  if (!hosts.ok()) GTEST_SKIP() << "skipped: needs CAP_NET_ADMIN (ip netns add failed)";
  // One PKI for the set, made once and copied to every host (here: one directory all can read).
  const auto init =
      RunVigil({"security", "init", dir.File("sec"), "--scenario", SourcePath(kScenario)});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  RunOnThreeHosts(dir, hosts, 151,
                  "--secure " + dir.File("sec") + " --peers " + Hosts::Address(1) + "," +
                      Hosts::Address(2) + "," + Hosts::Address(3));
  EXPECT_NE(ReadTextFile(dir.File("h1.out")).find("security: DDS Security on"), std::string::npos);
}

// The two shipped profiles differ in their transports and discovery only: every QoS profile below
// the participant is the same text (a set over several hosts behaves as one on one host).
TEST(SeveralHosts, TheHostsProfileHasTheOneHostProfilesQos) {
  auto below_participant = [](const std::string& path) {
    const auto text = ReadTextFile(path);
    const auto at = text.find("</participant>");
    return at == std::string::npos ? std::string() : text.substr(at);
  };
  const auto one = below_participant(SourcePath("deploy/profiles/vigil.xml"));
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(below_participant(SourcePath("deploy/profiles/vigil-hosts.xml")), one);
}

// What a host's part of a set is refused for, before anything starts (exit 2, naming it).
TEST(SeveralHosts, ABadPartOrPeerIsRefusedNamingIt) {
  ScratchDir dir("hosts-usage");
  const std::string s = SourcePath(kScenario);
  auto launch = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"launch", s, "--domain", "152", "--out", dir.File("o")};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunVigil(args);
  };
  auto r = launch({"--insecure", "--only", "world,agent/9"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--only: 'agent/9' is no participant or role of this run (its "
                       "participants: world, sensor/1"),
            std::string::npos)
      << r.err;
  r = launch({"--only", "sensor"});  // a fresh PKI per host would not let the hosts talk
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--only: the hosts of one set need one PKI"), std::string::npos) << r.err;
  r = launch({"--insecure", "--peers", "10.0.0.1,host-b"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--peers: 'host-b' is no IPv4 address"), std::string::npos) << r.err;
  r = launch({"--insecure", "--peers", "10.0.0.1", "--discovery-server", "10.0.0.1:11811"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("choose one way of discovery"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vigil::test
