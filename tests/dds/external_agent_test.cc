// A mobile agent written only against the IDL-generated types (tools/external_agent_example) takes
// the place of agent/2 in a central process set and is commanded by the planner.
#include <gtest/gtest.h>

#include <signal.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <thread>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "services/io/recording.h"
#include "tests/dds/set_support.h"
#include "tests/support/test_support.h"
#include "tools/common/run_summary.h"
#include "vigilPubSubTypes.h"

namespace vigil {
namespace {

// Plain (--insecure), and secure with the agent's own certificate from `vigil security init
// --external agent/2` (docs/protocol.md, "Secure sets").
class ExternalAgent : public ::testing::TestWithParam<bool> {};

TEST_P(ExternalAgent, JoinsACentralSetAsAgent2AndVisitsWhereThePlannerSendsIt) {
  const bool secure = GetParam();
  test::ScratchDir dir("dds-external");
  const std::string profile = test::SourcePath("deploy/profiles/vigil.xml");
  // Secure: the shipped scenario in 7 processes (fewer handshakes, see set_support.h).
  const std::string scenario =
      secure ? test::PackedScenario(dir) : test::SourcePath("sim/scenarios/visitation-team.json");
  const std::string domain = secure ? "147" : "127";
  std::string security = " --insecure", agent_security;
  if (secure) {
    const auto init = test::RunVigil(
        {"security", "init", dir.File("sec"), "--scenario", scenario, "--external", "agent/2"});
    ASSERT_EQ(init.exit_code, 0) << init.err;
    security = " --secure " + dir.File("sec");
    agent_security = " --security " + dir.File("sec/external/agent_2");
  }
  // A secure start-up that Fast DDS 2.9.1 leaves with a pair unauthenticated (the world then
  // names who never joined) is tried again, as the secure-set tests do (set_support.h); a plain
  // one once more, for the start-up that leaves a participant undiscovered for the whole
  // discovery timeout (as in ExternalAgentIn below: seen once here, under load, agent/2 unmatched
  // by everyone).
  const int attempts = secure ? 3 : 2;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const auto bg = test::RunShell(
        "{ " + test::VigilCli() + " launch " + scenario + " --variant central --domain " + domain +
        " --mission-time 30 --discovery-timeout 90" + security + " --external agent/2 --out " +
        dir.File("run") + " --profile " + profile + " > " + dir.File("launch.out") + " 2> " +
        dir.File("launch.err") + "; echo $? > " + dir.File("launch.rc") + "; } & echo $!");
    const int launcher = std::stoi(bg.out);
    // The agent joins once the set's processes run, as a user starts it after `vigil launch`.
    for (int i = 0; i < 150 && !std::filesystem::exists(dir.File("run/logs/logger.log")); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto agent = test::RunShell(
        test::BinaryDir() + "/tools/external_agent_example/vigil_external_agent --id 2 --domain " +
        domain + " --profile " + profile + agent_security + " --timeout 120");
    for (int i = 0; i < 600 && kill(launcher, 0) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_NE(kill(launcher, 0), 0) << "vigil launch did not finish";
    const auto err = test::ReadTextFile(dir.File("launch.err"));
    if (attempt + 1 < attempts && err.find("not every participant joined") != std::string::npos) {
      std::cerr << "start-up failed; retrying:\n" << err << "\n";
      std::filesystem::remove_all(dir.File("run"));
      continue;
    }
    EXPECT_EQ(agent.exit_code, 0) << agent.err;
    EXPECT_EQ(test::ReadTextFile(dir.File("launch.rc")), "0\n") << err;
    break;
  }
  const auto rec = io::ReadRecording(dir.File("run/run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  std::set<std::int32_t> visited_by_2;
  std::size_t commands_to_2 = 0;
  for (const auto& r : rec.records) {
    if (r.has_agent_command() && r.agent_command().agent() == 2) ++commands_to_2;
    if (r.has_sensor_query() && r.sensor_query().agent() == 2)
      visited_by_2.insert(r.sensor_query().stationary());
  }
  EXPECT_GT(commands_to_2, 2u);
  EXPECT_GT(visited_by_2.size(), 1u);
  const auto spec = runsum::SpecOfRecording(rec, dir.File("run/run.vrec"));
  const auto m = runsum::MetricsOfRecording(rec, spec);
  EXPECT_TRUE(m.AllVisited());
  EXPECT_EQ(m.missed_deadlines, 0u);
  // It flies as vigil's own agent/2 would: the recording is the in-process run's.
  EXPECT_TRUE(test::EqualsInProcessRun(dir.File("run/run.vrec"), scenario,
                                       {"--variant", "central", "--mission-time", "30"}));
}

// The example in every variant and mission: central pursuit (it flies the pursuit planner's
// commands), decentralized visitation and pursuit (it decides with vigil's own Coordinator on
// what it reads, as its teammates do), and the tours mission (it flies the schedule's routes and
// buys fuel at the depots). Each recording equals the in-process run's.
struct ExternalCase {
  const char* scenario;
  const char* variant;
  const char* domain;
  const char* agent = "2";
  const char* mission_time = "10";
};
class ExternalAgentIn : public ::testing::TestWithParam<ExternalCase> {};

TEST_P(ExternalAgentIn, EveryVariantAndMissionTheRecordingEqualsTheInProcessRun) {
  const auto c = GetParam();
  test::ScratchDir dir("dds-external-any");
  const std::string profile = test::SourcePath("deploy/profiles/vigil.xml");
  const std::string scenario = test::SourcePath(std::string("sim/scenarios/") + c.scenario);
  // Once in about fifteen runs (a fresh-clone rehearsal), a start-up of this set left the world
  // undiscovered by everyone for the whole discovery timeout, the cause not found (docs/runtime.md,
  // "Known limits"): such a start-up is printed and tried once more, in a directory of its own.
  std::string run;
  for (int attempt = 0; attempt < 2; ++attempt) {
    run = dir.File("run" + std::to_string(attempt));
    const auto bg = test::RunShell(
        "{ " + test::VigilCli() + " launch " + scenario + " --variant " + c.variant + " --domain " +
        c.domain + " --mission-time " + c.mission_time + " --insecure --external agent/" + c.agent +
        " --out " + run + " --profile " + profile + " > " + run + ".out 2> " + run +
        ".err; echo $? > " + run + ".rc; } & echo $!");
    const int launcher = std::stoi(bg.out);
    // The agent joins once the set's processes run, as a user starts it after `vigil launch`.
    for (int i = 0; i < 150 && !std::filesystem::exists(run + "/logs/logger.log"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto agent = test::RunShell(
        test::BinaryDir() + "/tools/external_agent_example/vigil_external_agent --id " + c.agent +
        " --domain " + c.domain + " --profile " + profile + " --timeout 60");
    for (int i = 0; i < 600 && kill(launcher, 0) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_NE(kill(launcher, 0), 0) << "vigil launch did not finish";
    const auto err = test::ReadTextFile(run + ".err");
    if (attempt == 0 && err.find("not every participant joined") != std::string::npos) {
      std::cerr << "start-up failed; trying once more:\n" << err << "\n";
      continue;
    }
    EXPECT_EQ(agent.exit_code, 0) << agent.err;
    ASSERT_EQ(test::ReadTextFile(run + ".rc"), "0\n") << err;
    break;
  }
  std::size_t states_of_agent = 0;
  for (const auto& r : io::ReadRecording(run + "/run.vrec").records)
    states_of_agent += r.has_agent_state() && r.agent_state().agent() == std::stoul(c.agent);
  EXPECT_GT(states_of_agent, 100u);
  EXPECT_TRUE(test::EqualsInProcessRun(run + "/run.vrec", scenario,
                                       {"--variant", c.variant, "--mission-time", c.mission_time}));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ExternalAgentIn,
    ::testing::Values(ExternalCase{"pursuit-A2.json", "central", "165"},
                      ExternalCase{"visitation-team.json", "decentralized", "166"},
                      ExternalCase{"pursuit-B2.json", "decentralized", "167"},
                      ExternalCase{"fuel-two-prices.json", "central", "176", "1", "25"},
                      ExternalCase{"tours-team.json", "decentralized", "179", "2", "40"}),
    [](const auto& p) {
      std::string n = std::string(p.param.scenario) + "_" + p.param.variant;
      for (auto& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// Alone on a domain it gives up after --timeout with a message and exit 1, and leaves cleanly
// (a participant left to static destructors used to end it with a segmentation fault).
TEST(ExternalAgentAlone, GivesUpAfterItsTimeoutNamingWhatIsMissing) {
  const auto agent = test::RunShell(
      test::BinaryDir() +
      "/tools/external_agent_example/vigil_external_agent --id 2 --domain 148 --timeout 1 "
      "--profile " +
      test::SourcePath("deploy/profiles/vigil.xml"));
  EXPECT_EQ(agent.exit_code, 1) << agent.err;
  EXPECT_NE(agent.err.find("agent/2: no MissionConfig on domain 148 within 1 s"), std::string::npos)
      << agent.err;
}

// An external participant started before the set maps the domain's shared-memory ports, which can
// leave the set's world undiscovered: the launcher names the process that holds them.
TEST(ExternalAgentFirst, TheLauncherWarnsNamingTheProcessThatHoldsTheDomainsPorts) {
  test::ScratchDir dir("dds-external-first");
  const std::string profile = test::SourcePath("deploy/profiles/vigil.xml");
  const auto agent_bg = test::RunShell(
      test::BinaryDir() +
      "/tools/external_agent_example/vigil_external_agent --id 2 --domain 169 --timeout 6 "
      "--profile " +
      profile + " > /dev/null 2>&1 & echo $!");
  const int agent = std::stoi(agent_bg.out);
  std::this_thread::sleep_for(std::chrono::seconds(1));  // it has joined the domain
  const auto r = test::RunShell(test::VigilCli() + " launch " +
                                test::SourcePath("sim/scenarios/visitation-team.json") +
                                " --domain 169 --mission-time 1 --discovery-timeout 3 --insecure"
                                " --external agent/2 --out " +
                                dir.File("run") + " --profile " + profile);
  kill(agent, SIGTERM);
  EXPECT_NE(r.err.find("warning: process " + std::to_string(agent) +
                       " (not of this set) already holds shared-memory ports of domain 169"),
            std::string::npos)
      << r.err;
}

// An agent/2 written against another DDS set-up, with two mistakes a foreign participant makes:
// its AgentState writer is best-effort and volatile, and it registered the Clock type under a
// name of its own. The set cannot start, and the world's failure says who differs, on which
// topic and how, instead of only that agent/2 is missing.
TEST(ForeignParticipant, AQosOrTypeNameThatDiffersIsNamedInTheStartUpFailure) {
  namespace dds = eprosima::fastdds::dds;
  test::ScratchDir dir("dds-foreign-qos");
  const std::string profile = test::SourcePath("deploy/profiles/vigil.xml");
  // The set starts first, as a user starts an external agent: a participant that exists before
  // `vigil launch` maps the domain's shared-memory ports, and the launcher cannot clear what an
  // earlier set left there (shm_cleanup.h, RemoveDomainPorts).
  const auto bg = test::RunShell(
      "{ " + test::VigilCli() + " launch " +
      test::SourcePath("sim/scenarios/visitation-team.json") +
      " --variant central --domain 173 --insecure --external agent/2 --discovery-timeout 10"
      " --mission-time 5 --profile " +
      profile + " --out " + dir.File("run") + " > " + dir.File("launch.out") + " 2>&1; echo $? > " +
      dir.File("launch.rc") + "; } & echo $!");
  const int launcher = std::stoi(bg.out);
  // UDP on 127.0.0.1 only, as a participant of another vendor talks (docs/protocol.md, "Other DDS
  // implementations"): it maps none of the set's shared-memory ports.
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos pq;
  pq.name("agent/2");
  pq.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = 64;
  pq.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
  pq.wire_protocol().builtin.initialPeersList.push_back(peer);
  pq.wire_protocol().builtin.avoid_builtin_multicast = true;
  dds::DomainParticipant* p = factory->create_participant(173, pq);
  ASSERT_NE(p, nullptr);
  dds::TypeSupport state(new vigil_idl::AgentStatePubSubType());
  state.register_type(p);
  dds::TypeSupport clock(new vigil_idl::ClockPubSubType());
  clock.register_type(p, "Clock");
  dds::PublisherQos pub_qos;
  pub_qos.partition().push_back("agent/2");
  dds::Publisher* pub = p->create_publisher(pub_qos);
  dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  wq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  ASSERT_NE(
      pub->create_datawriter(
          p->create_topic("vigil/AgentState", state.get_type_name(), dds::TOPIC_QOS_DEFAULT), wq),
      nullptr);
  dds::Subscriber* sub = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(sub->create_datareader(p->create_topic("vigil/Clock", "Clock", dds::TOPIC_QOS_DEFAULT),
                                   dds::DATAREADER_QOS_DEFAULT),
            nullptr);
  for (int i = 0; i < 600 && kill(launcher, 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  p->delete_contained_entities();
  factory->delete_participant(p);
  ASSERT_NE(kill(launcher, 0), 0) << "vigil launch did not finish";
  const std::string all = test::ReadTextFile(dir.File("launch.out"));
  EXPECT_NE(test::ReadTextFile(dir.File("launch.rc")), "0\n") << all;
  EXPECT_NE(all.find("not every participant joined"), std::string::npos) << all;
  EXPECT_NE(all.find("agent/2's writer of vigil/AgentState: best-effort"), std::string::npos)
      << all;
  EXPECT_NE(all.find("agent/2's reader of vigil/Clock: type 'Clock', not 'vigil_idl::Clock'"),
            std::string::npos)
      << all;
  // The members that waited for agent/2 say that the world gave up, and who is unmatched besides
  // it (not the world's own endpoints, which left with it). At least one: the launcher stops the
  // others once the world has exited, and a member it stops first says nothing.
  int told = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("run/logs"))) {
    const std::string log = test::ReadTextFile(e.path().string());
    if (log.find("the world left") == std::string::npos) continue;
    ++told;
    // "... unmatched here besides the world: SensorQuery writers of agent/1, agent/2 not matched;
    // ..." (agent/1 too when it had not matched yet either).
    const auto at = log.find("unmatched here besides the world:");
    ASSERT_NE(at, std::string::npos) << log;
    const std::string unmatched = log.substr(at, log.find('\n', at) - at);
    EXPECT_NE(unmatched.find("agent/2"), std::string::npos) << log;
    EXPECT_EQ(unmatched.find("of world"), std::string::npos) << log;
  }
  EXPECT_GE(told, 1) << all;
}

INSTANTIATE_TEST_SUITE_P(Sets, ExternalAgent, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "Secure" : "Plain"; });

}  // namespace
}  // namespace vigil
