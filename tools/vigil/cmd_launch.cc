// `vigil launch SCENARIO`: starts the whole DDS process set of a run (world, sensors, agents,
// planner, logger) on its own domain, waits for it to finish, stops every process cleanly and
// prints the summary. DIR/run.vrec, DIR/manifest.json, DIR/processes.json, DIR/logs/NAME.log.
// It also keeps the set going: it tells the world at once when a process dies (vigil/Control),
// applies the fault schedule to the real processes (SIGKILL, SIGSTOP/SIGCONT, a fresh process),
// respawns the dead with --respawn, and removes what killed processes left in /dev/shm.
#include <fcntl.h>
#include <signal.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include "services/convert/runtime_convert.h"
#include "services/dds/dds_transport.h"
#include "services/dds/endpoints.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/os/scoped_interrupt.h"
#include "sim/lockstep.h"
#include "sim/process_plan.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/command.h"
#include "tools/vigil/launch_process.h"
#include "tools/vigil/launch_security.h"
#include "tools/vigil/shm_cleanup.h"

namespace vigil::cmd {
namespace {

int Launch(const std::vector<std::string>& args) {
  cli::ArgParser p("vigil launch",
                   "run a mission as a DDS process set (one process per participant)");
  std::string scenario, variant, out_dir = "out/launch", profile, json_path, external, faults;
  std::string log_level = "info", secure_dir, only, discovery_server, peers_text;
  bool insecure = false;
  int domain = 17, respawn = 0, view_port = 0;
  double rate = 0, mission_time = 0, discovery_timeout = 30;
  p.Positional("SCENARIO", "scenario file (JSON)", &scenario);
  p.Option("variant", "central | decentralized (default: the scenario's)", &variant);
  p.Choices("variant", {"central", "decentralized"});
  p.Option("domain", "DDS domain id of this set (0..232); every set on the host needs its own",
           &domain);
  p.Option("out", "output directory (run.vrec, manifest.json, processes.json, logs/)", &out_dir);
  p.Option("rate", "free-running: steps per second of wall clock (0 = lock-step)", &rate);
  p.Option("mission-time", "override runtime.mission_time", &mission_time);
  p.Option("profile", "Fast DDS XML profile (default: the one built next to the executables)",
           &profile);
  p.Option("discovery-timeout",
           "seconds every process may take to find the others (default 30; 120 in a secure set, "
           "whose handshakes take long on a loaded machine)",
           &discovery_timeout);
  p.Option("json", "write the summary as JSON", &json_path);
  p.Option("external",
           "a participant you start yourself (e.g. agent/2: tools/external_agent_example)",
           &external);
  p.Option("fault",
           "faults added to runtime.faults, comma-separated STEP:PARTICIPANT:KIND[:SECONDS] "
           "(KIND crash, restart, start, pause; e.g. 200:agent/2:crash,350:agent/2:restart)",
           &faults);
  p.Option("respawn", "restart a process that died, at most N times each (0 = never)", &respawn);
  p.Option("log-level",
           "level of the processes' logs in DIR/logs (trace, debug, info, warn, error)",
           &log_level);
  p.Choices("log-level", {"trace", "debug", "info", "warn", "error", "off"});
  p.Option("secure",
           "security directory to use (vigil security init); default: a fresh PKI for this run in "
           "OUT/security",
           &secure_dir);
  p.Switch("insecure", "run without DDS Security (anyone on the domain can read and forge)",
           &insecure);
  p.Option("only",
           "start only these participants or roles, comma-separated (e.g. world,planner,logger or "
           "sensor): the part of the set on this host; the rest runs elsewhere (docs/hosts.md)",
           &only);
  p.Option("discovery-server",
           "ADDRESS:PORT[;ADDRESS:PORT] of Fast DDS discovery servers (fast-discovery-server) that "
           "every process of this host uses instead of its initial peers (docs/hosts.md)",
           &discovery_server);
  p.Option("peers",
           "IPv4 addresses of every host of the set, comma-separated: unicast discovery across "
           "hosts (what a secure set uses; docs/hosts.md)",
           &peers_text);
  p.Option("view",
           "also start `vigil view` on 127.0.0.1:PORT: a web page of the running set (an "
           "observer, not part of the lock-step; docs/view.md)",
           &view_port);
  p.Parse(args);
  if (p.Given("view") && (view_port < 1 || view_port > 65535))
    throw cli::UsageError("--view: expected a port 1..65535");
  const std::vector<std::string> peers = ParsePeers(peers_text);
  if (!peers.empty() && !discovery_server.empty())
    throw cli::UsageError("--peers and --discovery-server: choose one way of discovery");
  if (domain < 0 || domain > 232) throw cli::UsageError("--domain: expected 0..232");
  if (respawn < 0) throw cli::UsageError("--respawn: expected a count >= 0");
  if (!(rate >= 0.0) || !std::isfinite(rate))
    throw cli::UsageError("--rate: expected steps per second >= 0 (0 = lock-step)");
  discovery_timeout =
      cli::PositiveOverride(p, "discovery-timeout", discovery_timeout, discovery_timeout);
  sim::MissionSpec spec = convert::LoadMissionSpec(scenario);
  if (!variant.empty()) sim::ParseVariant(variant, &spec.runtime.variant);
  spec.runtime.mission_time =
      cli::PositiveOverride(p, "mission-time", mission_time, spec.runtime.mission_time);
  if (!profile.empty()) io::RequireXmlFile(profile);
  std::string why;
  if (!sim::AddFaults(faults, &spec, &why)) throw cli::UsageError("--fault: " + why);
  if (auto e = spec.Validate()) throw io::InputError("--mission-time/--fault", *e);
  const std::string bin = ExeDir() + "/../services/bin";
  if (profile.empty()) profile = bin + "/vigil.xml";
  runsum::MakeDirs(out_dir + "/logs");
  const std::string vrec = out_dir + "/run.vrec";
  std::filesystem::remove(vrec);
  // A host without the world learns the run's id from its MissionConfig (for vigil/Control).
  std::string run_id = NewRunId();
  if (!external.empty()) {
    const auto plan = sim::PlanProcesses(spec);
    if (std::none_of(plan.begin(), plan.end(), [&](const auto& q) { return q.name == external; }))
      throw cli::UsageError("--external: this run has no participant named '" + external + "'");
  }
  const auto here = SelectParticipants(sim::PlanProcesses(spec), only);
  if (external == "world") throw cli::UsageError("--external: the world runs in vigil launch");
  const bool world_here = here.front().role == sim::Role::kWorld;
  if (!world_here) run_id.clear();
  const bool logger_here = here.back().role == sim::Role::kLogger;
  if (!only.empty() && secure_dir.empty() && !insecure)
    throw cli::UsageError(
        "--only: the hosts of one set need one PKI: create it once with `vigil security init`, "
        "copy it to every host and pass --secure DIR (or run --insecure)");
  if (!discovery_server.empty()) {
    // Fast DDS turns every participant created with simple discovery into a client of these
    // servers; the children inherit it.
    setenv("ROS_DISCOVERY_SERVER", discovery_server.c_str(), 1);
  }
  const LaunchSecurity security = PrepareSecurity(spec, secure_dir, insecure, out_dir, external);
  if (security.enabled && !p.Given("discovery-timeout")) discovery_timeout = 120;
  // A big one-host set gets a Discovery Server of its own (plain sets: DDS Security with a
  // Discovery Server aborts in Fast DDS 2.9.1, docs/hosts.md); the launcher and a viewer count.
  LaunchChild own_server;
  const std::size_t participants = here.size() + 2;
  if (discovery_server.empty() && peers.empty() && only.empty()) {
    if (security.enabled && participants > kInitialPeersRange)
      throw cli::UsageError(
          "a secure set of " + std::to_string(participants) +
          " participants is too big for one host's initial-peer discovery (at most " +
          std::to_string(kInitialPeersRange) +
          "), and DDS Security with a Discovery Server aborts in Fast DDS 2.9.1: pack its "
          "stationary agents (runtime.sensors_per_process) or run it --insecure");
    if (!security.enabled && participants > kOwnDiscoveryServerAbove) {
      own_server = OwnDiscoveryServer(11811 + domain, out_dir + "/logs/discovery_server.log");
      discovery_server = "127.0.0.1:" + std::to_string(11811 + domain);
      setenv("ROS_DISCOVERY_SERVER", discovery_server.c_str(), 1);
    }
  }
  // A pause shorter than the step timeout is survived: nobody may drop a silent process sooner.
  const std::string lease = PrintNumber(spec.runtime.step_timeout + 2);
  // Fast DDS 2.9.1 with simple discovery aborts a process of a big set (PDP.cpp:1140) when many
  // participants leave at once: such a set's processes leave without saying so, and this
  // launcher removes what they leave in /dev/shm (docs/runtime.md, "Teardown").
  const bool leave_silently =
      discovery_server.empty() && sim::PlanProcesses(spec).size() + 2 > kOwnDiscoveryServerAbove;

  std::vector<LaunchChild> children;
  std::set<std::string> late;  // absent until a "start" fault
  for (const auto& f : spec.runtime.faults)
    if (f.kind == sim::FaultKind::kStart) late.insert(f.participant);
  for (const auto& proc : here) {
    if (proc.name == external) {
      continue;
    }
    LaunchChild c;
    c.name = proc.name;
    c.role = proc.role;
    c.argv = {bin + "/vigil-" + sim::RoleName(proc.role),
              "--domain",
              std::to_string(domain),
              "--profile",
              profile,
              "--discovery-timeout",
              std::to_string(discovery_timeout),
              "--lease",
              lease,
              "--log-level",
              log_level};
    // Members follow this launcher's world; on a host without it, the oldest run on the domain.
    if (world_here) c.argv.insert(c.argv.end(), {"--run-id", run_id});
    if (security.enabled) c.argv.insert(c.argv.end(), {"--security", security.dir});
    if (!peers.empty()) c.argv.insert(c.argv.end(), {"--peers", peers_text});
    if (leave_silently) c.argv.insert(c.argv.end(), {"--leave-silently", "1"});
    if (!external.empty()) c.argv.insert(c.argv.end(), {"--external", external});
    std::string ids;
    for (auto id : proc.ids) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    switch (proc.role) {
      case sim::Role::kWorld:
        c.argv.insert(c.argv.end(), {"--scenario", scenario, "--variant",
                                     sim::VariantName(spec.runtime.variant)});
        if (mission_time > 0)
          c.argv.insert(c.argv.end(), {"--mission-time", std::to_string(mission_time)});
        if (rate > 0) c.argv.insert(c.argv.end(), {"--rate", std::to_string(rate)});
        if (!faults.empty()) c.argv.insert(c.argv.end(), {"--fault", faults});
        break;
      case sim::Role::kSensor:
        c.argv.insert(c.argv.end(), {"--ids", ids});
        break;
      case sim::Role::kAgent:
        c.argv.insert(c.argv.end(), {"--id", ids});
        break;
      case sim::Role::kLogger:
        c.argv.insert(c.argv.end(), {"--out", vrec});
        break;
      case sim::Role::kPlanner:
        break;
    }
    std::string file = proc.name;
    std::replace(file.begin(), file.end(), '/', '_');
    c.log = out_dir + "/logs/" + file + ".log";
    children.push_back(std::move(c));
  }

  // Ctrl-C (or SIGTERM) is forwarded to the set, which ends its run cleanly; the launcher keeps
  // reaping its children whatever else arrives.
  const ScopedInterrupt interrupt(ScopedInterrupt::Second::kIgnored);
  const std::atomic<bool>& stop_requested = *ScopedInterrupt::flag();
  // What earlier killed sets left and nobody holds goes first (a newcomer on a dead process's
  // shared-memory port is not reliably discovered); then what this set creates is tracked.
  shm::RemoveLeftovers({}, 60.0);
  std::set<int> holders;
  shm::RemoveDomainPorts(domain, &holders);
  if (!holders.empty()) {
    // The one start-up failure seen with an external participant: it was started at the same
    // moment as the set and held the domain's ports (docs/runtime.md, "Known limits").
    std::cerr << "vigil launch: warning: process" << (holders.size() > 1 ? "es" : "");
    for (const int pid : holders) std::cerr << " " << pid;
    std::cerr << " (not of this set) already " << (holders.size() > 1 ? "hold" : "holds")
              << " shared-memory ports of domain " << domain
              << ": another set, or a participant started before this one. Fast DDS 2.9 may then "
                 "not discover this set's world; start external participants after vigil launch\n";
  }
  const auto shm_before = shm::Snapshot();
  // The launcher's own participant: it follows the Clock (to apply faults at their steps and to
  // learn whom the world dropped) and tells the world of deaths on vigil/Control.
  std::unique_ptr<ddsbus::DdsTransport> bus;
  try {
    bus = std::make_unique<ddsbus::DdsTransport>(domain, ddsbus::kLauncher, profile, 0.0, -1,
                                                 security.PropertiesOf(ddsbus::kLauncher), peers);
    bus->CreateEndpoints({}, {sim::Topic::kClock});
    bus->CreateControl(true, true);
    bus->SubscribeConfig();  // whose Clocks are our run's (below); the run id, without the world
  } catch (const cli::UsageError&) {
    throw;
  } catch (const std::exception& e) {
    throw cli::UsageError(std::string("cannot join DDS domain ") + std::to_string(domain) + ": " +
                          e.what());
  }
  // Started once nothing can fail before the set's processes are reaped (its clients find it
  // whenever it comes up).
  if (!own_server.argv.empty()) {
    Spawn(own_server);
    if (!WaitForDiscoveryServer(own_server.log, 10.0))
      std::cerr << "vigil launch: the set's discovery server did not say it runs within 10 s ("
                << LastLine(own_server.log) << "); starting the set anyway\n";
  }
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json procs = nlohmann::json::array();
  LaunchChild viewer;  // not part of the set: the world never waits for it
  // The viewer starts right after the world, and the members once it observes the run (or after
  // a bound): a set can be over in a few seconds, before a late viewer (a secure one has a
  // handshake to do with the world) saw anything of it.
  const auto start_viewer = [&] {
    if (view_port <= 0 || viewer.pid > 0) return;
    viewer.name = "view";
    viewer.argv = {ExeDir() + "/vigil",
                   "view",
                   "--domain",
                   std::to_string(domain),
                   "--port",
                   std::to_string(view_port),
                   "--profile",
                   profile,
                   "--wait",
                   std::to_string(discovery_timeout),
                   "--exit-when-done"};
    if (security.enabled) viewer.argv.insert(viewer.argv.end(), {"--security", security.dir});
    viewer.log = out_dir + "/logs/view.log";
    Spawn(viewer);
    std::cerr << "vigil launch: the set's view: http://127.0.0.1:" << view_port << "/ (log "
              << viewer.log << ")\n";
    // Bounded well inside the world's discovery timeout, which runs from the world's start.
    const double bound = std::min(10.0, discovery_timeout / 3);
    if (world_here && !WaitForLogLine(viewer.log, "observing run", bound))
      std::cerr << "vigil launch: the view did not observe the run within " << PrintNumber(bound)
                << " s (" << LastLine(viewer.log) << "); starting the set anyway\n";
  };
  if (!world_here) start_viewer();
  for (auto& c : children) {
    if (late.count(c.name)) continue;
    if (c.role != sim::Role::kWorld) start_viewer();
    Spawn(c);
    // A secure set's participants start a quarter second apart: every pair does a handshake,
    // and with all starting at once Fast DDS 2.9.1 left pairs unauthenticated more often
    // (docs/security.md).
    if (security.enabled) std::this_thread::sleep_for(std::chrono::milliseconds(250));
    procs.push_back(
        {{"name", c.name}, {"pid", c.pid}, {"command", CommandLine(c.argv)}, {"log", c.log}});
  }
  start_viewer();  // a set of late starters only
  out::WriteJson(out_dir + "/processes.json", {{"processes", procs}, {"launcher_pid", getpid()}});
  std::cerr << "vigil launch: " << procs.size() << " processes on domain " << domain << " (logs in "
            << out_dir << "/logs)";
  if (!only.empty()) {
    std::string names;
    for (const auto& c : children) names += (names.empty() ? "" : ", ") + c.name;
    std::cerr << "; this host runs " << names << " of the set's " << sim::PlanProcesses(spec).size()
              << (world_here ? "" : ", with the world on another host");
  }
  if (const auto per = sim::SensorsPerProcess(spec); per > 1)
    std::cerr << "; " << spec.stationary.size() << " stationary agents, " << per
              << " per vigil-sensor"
              << (spec.runtime.sensors_per_process == 0 ? " (chosen for the set's size)" : "");
  if (!discovery_server.empty())
    std::cerr << "; discovery server " << discovery_server
              << (own_server.pid > 0
                      ? " (the set's own: more than " + std::to_string(kOwnDiscoveryServerAbove) +
                            " participants)"
                      : "");
  if (!peers.empty()) std::cerr << "; peers " << peers_text;
  if (!spec.runtime.faults.empty())
    std::cerr << ", " << spec.runtime.faults.size() << " scheduled faults";
  std::cerr << "\nvigil launch: security: " << security.Describe() << "\n";
  if (!security.external_bundle.empty())
    std::cerr << "vigil launch: " << external
              << "'s identity and permissions: " << security.external_bundle
              << " (pass it to your participant)\n";
  if (!external.empty())
    std::cerr << "vigil launch: waiting for the external participant " << external << " on domain "
              << domain << "\n";

  LaunchChild* world = world_here ? &children.front() : nullptr;
  auto find = [&](const std::string& name) -> LaunchChild* {
    for (auto& c : children)
      if (c.name == name) return &c;
    return nullptr;
  };
  using Clock = std::chrono::steady_clock;
  std::string first_failure;
  std::vector<std::string> losses;  // what the launcher saw die during the run
  bool forwarded = false, started = false;
  Clock::time_point world_done{}, failure_at{};
  bool termed = false, killed = false;
  std::string final_reason;  // the final Clock's end reason, once seen
  // What the set costs while it steps: the children's CPU and context switches from Clock 0 to
  // the final Clock as this launcher sees them (its poll is 10 ms), and how long start-up took.
  // The set's cost is read from /proc between the first Clock and the last one before the final
  // Clock, while every process still runs (members exit at the final Clock, and an exited
  // process's counts are gone), at most every 50 ms so that reading costs the set nothing.
  ProcessCost cost_at_start, cost_at_end;
  std::uint64_t cost_first_step = 0, cost_last_step = 0;
  Clock::time_point cost_read{};
  double startup_seconds = 0.0;
  std::uint64_t seen_step = 0;  // Clocks seen so far: 0 .. seen_step - 1
  // Fast DDS never discovers a newcomer on the ports of a participant that died while the others
  // still keep it (until its lease expires): every restarted process gets ids no one had.
  int next_participant_id = static_cast<int>(children.size()) + 2;
  auto restart = [&](LaunchChild& c, const char* reason) {
    if (c.running) return;
    auto argv = RejoinArgv(c);
    argv.insert(argv.end(), {"--participant-id", std::to_string(next_participant_id)});
    next_participant_id =
        next_participant_id >= 63 ? static_cast<int>(children.size()) + 2 : next_participant_id + 1;
    std::swap(argv, c.argv);
    Spawn(c, true);
    std::swap(argv, c.argv);
    std::cerr << "vigil launch: " << reason << " " << c.name << " (pid " << c.pid << ")\n";
  };
  // A scheduled restart or start, once: on the Clock before its step, or the world's note.
  std::set<const sim::FaultSpec*> started_faults;
  std::vector<const sim::FaultSpec*> awaited;
  std::size_t notes_seen = 0;
  auto start_scheduled = [&](const sim::FaultSpec& f) {
    LaunchChild* c = find(f.participant);
    if (c == nullptr || !started_faults.insert(&f).second) return;
    if (c->running) {  // the crash's kill has not been reaped yet
      int st = 0;
      waitpid(c->pid, &st, 0);
      c->running = false, c->status = st;
    }
    restart(*c, f.kind == sim::FaultKind::kStart ? "fault: start" : "fault: restart");
  };
  for (;;) {
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
      if (pid == own_server.pid && own_server.running) {
        own_server.running = false, own_server.status = status;
        std::cerr << "vigil launch: the set's discovery server exited (" << Describe(own_server)
                  << "): " << LastLine(own_server.log) << "\n";
      }
      for (auto& c : children) {
        if (c.pid != pid || !c.running) continue;
        c.running = false, c.status = status;
        if (&c == world || world_done != Clock::time_point{}) continue;
        if (c.expected_exit) {
          if (c.killed_wall_ns != 0)  // a scheduled crash: the world learns when it happened
            bus->PublishControl(ddsbus::ControlNote{run_id, c.name, ddsbus::kDiedEvent,
                                                    "fault: crash, " + Describe(c), "",
                                                    c.killed_wall_ns});
          c.killed_wall_ns = 0;
          continue;
        }
        const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        if (clean) continue;  // a member leaves cleanly after the final Clock
        if (!started || stop_requested) {
          if (!clean && first_failure.empty() &&
              !(stop_requested && WIFEXITED(status) && WEXITSTATUS(status) == 130))
            first_failure = c.name, failure_at = Clock::now();
          continue;
        }
        if (WIFEXITED(status) && WEXITSTATUS(status) == 3) continue;  // the world dropped it
        if (world == nullptr &&
            LastLine(c.log).find("the world stopped answering") != std::string::npos) {
          // The world on another host is gone: the run is over, nobody is respawned.
          if (world_done == Clock::time_point{}) world_done = Clock::now();
          continue;
        }
        if (c.role == sim::Role::kLogger && WIFEXITED(status)) {
          // A logger that gives up (e.g. its disk is full) cannot be helped by a new one: the
          // run ends, naming it; the world stops holding the clock for it.
          if (first_failure.empty()) first_failure = c.name, failure_at = Clock::now();
          continue;
        }
        // A death during the run: the world hears of it at once and goes on without it.
        bus->PublishControl(
            ddsbus::ControlNote{run_id, c.name, ddsbus::kDiedEvent, Describe(c), "", 0});
        losses.push_back(c.name + " (" + Describe(c) + ")");
        std::cerr << "vigil launch: " << c.name << " died (" << Describe(c)
                  << "); the set goes on without it\n";
        if (c.restarts < respawn) {
          ++c.restarts;
          restart(c, "respawned");
        }
      }
    }
    const auto now = Clock::now();
    if (run_id.empty())
      bus->With([&](ddsbus::Received& rx) {
        if (!rx.configs.empty()) run_id = rx.configs.begin()->first;  // the oldest run
      });
    // Follow the clock: scheduled faults act on the real processes at their steps.
    // Only our run's Clocks: those of the world that announced our run's MissionConfig (another
    // set on the domain, which our world refuses to join, has a world and a Clock too).
    std::vector<sim::Clock> clocks;
    bus->With([&](ddsbus::Received& rx) {
      const auto ours = run_id.empty() ? rx.configs.end() : rx.configs.find(run_id);
      for (auto it = rx.by_step.begin(); it != rx.by_step.end();) {
        for (const auto& e : it->second)
          if (const auto* c = std::get_if<sim::Clock>(&e.payload); c && e.source == "world" &&
                                                                   ours != rx.configs.end() &&
                                                                   e.origin == ours->second.origin)
            clocks.push_back(*c);
        it = rx.by_step.erase(it);
      }
    });
    std::sort(clocks.begin(), clocks.end(),
              [](const sim::Clock& a, const sim::Clock& b) { return a.step < b.step; });
    for (const auto& ck : clocks) {
      if (ck.step < seen_step) continue;
      if (ck.step > seen_step && started)
        std::cerr << "vigil launch: Clocks " << seen_step << " to " << ck.step - 1
                  << " did not reach this launcher\n";
      seen_step = ck.step + 1;
      if (!started) {
        cost_at_start = CostOf(children);
        cost_first_step = cost_last_step = ck.step;
        cost_read = now;
        startup_seconds = std::chrono::duration<double>(now - start).count();
      }
      started = true;
      // Every 0.25 s: reading /proc for ~10 threads of each process every 50 ms made this
      // launcher ~13 % of the set's CPU (perf), on the cores the set steps on.
      if (!ck.final && ck.step > cost_last_step &&
          std::chrono::duration<double>(now - cost_read).count() >= 0.25) {
        cost_at_end = CostOf(children);
        cost_last_step = ck.step;
        cost_read = now;
      } else if (ck.final && cost_last_step == cost_first_step && ck.step > cost_first_step + 1) {
        // A run shorter than the 0.25 s between readings: read at the final Clock, which the
        // members are only receiving now (the steps before it are done).
        cost_at_end = CostOf(children);
        cost_last_step = ck.step - 1;
      }
      if (ck.final) {
        final_reason = ck.end_reason;
        if (world == nullptr && world_done == Clock::time_point{}) world_done = now;
      }
      for (const auto& n : ck.dropped)
        if (LaunchChild* c = find(n); c && c->running && !c->expected_exit) {
          c->expected_exit = true;  // dropped by the world: it leaves by itself (exit 3)
        }
      for (const auto& f : spec.runtime.faults) {
        LaunchChild* c = find(f.participant);
        if (c == nullptr) continue;
        if (f.step == ck.step && f.kind == sim::FaultKind::kCrash && c->running) {
          c->expected_exit = true;
          c->killed_wall_ns = sim::WallNanos();
          kill(c->pid, SIGKILL);
          std::cerr << "vigil launch: fault at step " << f.step << ": crash " << c->name << "\n";
        } else if (f.step == ck.step && f.kind == sim::FaultKind::kPause && c->running) {
          kill(c->pid, SIGSTOP);
          c->stopped = true;
          c->resume_at = now + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(f.seconds));
          std::cerr << "vigil launch: fault at step " << f.step << ": pause " << c->name << " for "
                    << PrintNumber(f.seconds) << " s\n";
        } else if ((f.kind == sim::FaultKind::kRestart || f.kind == sim::FaultKind::kStart) &&
                   f.step == ck.step + 1 && c->role != sim::Role::kLogger) {
          start_scheduled(f);  // a step ahead: the world holds the boundary until it has joined
        }
      }
    }
    // The world holds a scheduled join's boundary and says so ("awaited", repeated): the start
    // does not depend on this launcher having seen the Clock before it.
    bus->With([&](ddsbus::Received& rx) {
      for (; notes_seen < rx.notes.size(); ++notes_seen) {
        const auto& n = rx.notes[notes_seen];
        if (n.event != ddsbus::kAwaitedEvent || (!run_id.empty() && n.run_id != run_id)) continue;
        for (const auto& f : spec.runtime.faults)
          if ((f.kind == sim::FaultKind::kRestart || f.kind == sim::FaultKind::kStart) &&
              f.participant == n.participant && std::to_string(f.step) == n.detail)
            awaited.push_back(&f);
      }
    });
    for (const auto* f : awaited)
      if (LaunchChild* c = find(f->participant); c && c->role != sim::Role::kLogger)
        start_scheduled(*f);
    awaited.clear();
    // A logger's restart is not tied to a step: the world holds the clock until it is back.
    for (const auto& f : spec.runtime.faults)
      if (f.kind == sim::FaultKind::kRestart) {
        LaunchChild* c = find(f.participant);
        if (c && c->role == sim::Role::kLogger && !c->running && c->expected_exit &&
            c->restarts == 0 && seen_step <= f.step + 1) {
          ++c->restarts;
          restart(*c, "fault: restart");
        }
      }
    for (auto& c : children)
      if (c.stopped && now >= c.resume_at) {
        kill(c.pid, SIGCONT);
        c.stopped = false;
      }
    bool any = false;
    for (const auto& c : children) any = any || c.running;
    if (!any) break;
    if (stop_requested && !forwarded && world != nullptr && world->running) {
      kill(world->pid, SIGTERM);  // the world ends the run: final Clock, the logger closes the file
      forwarded = true;
    } else if (stop_requested && !forwarded && world == nullptr) {
      for (const auto& c : children)  // this host's part leaves; the world goes on without it
        if (c.running) kill(c.pid, SIGCONT), kill(c.pid, SIGTERM);
      forwarded = true;
    }
    if (world != nullptr && !world->running && world_done == Clock::time_point{}) world_done = now;
    // A process failed before the run started: the world would wait out its discovery timeout.
    if (!first_failure.empty() && world != nullptr && world->running && !forwarded &&
        now - failure_at > std::chrono::seconds(2)) {
      kill(world->pid, SIGTERM);
      forwarded = true;
    }
    const bool ending = world_done != Clock::time_point{};
    // A world killed by a signal sends no final Clock, and its members would learn of it only
    // when its lease expires (runtime.step_timeout, ~13 s with the defaults); a world that failed
    // before Clock 0 (refused a busy domain, gave up on a member) leaves members that wait out
    // their discovery timeout for it. Either way there is no run to finish: stop them now (after
    // 1 s in the second case, in which the members that saw the world leave say who was missing).
    const bool world_gone = world != nullptr && !world->running;
    const bool world_killed = world_gone && WIFSIGNALED(world->status);
    const bool never_ran =
        world_gone && !started && !(WIFEXITED(world->status) && WEXITSTATUS(world->status) == 0);
    if (ending && !termed &&
        (world_killed || (never_ran && now - world_done > std::chrono::seconds(1)) ||
         now - world_done > std::chrono::seconds(15))) {
      for (const auto& c : children)
        if (c.running) kill(c.pid, SIGCONT), kill(c.pid, SIGTERM);
      termed = true;
    }
    if (ending && !killed && now - world_done > std::chrono::seconds(25)) {
      for (const auto& c : children)
        if (c.running) kill(c.pid, SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (viewer.pid > 0 && waitpid(viewer.pid, nullptr, WNOHANG) == 0) {
    kill(viewer.pid, SIGTERM);  // it exits by itself after the final Clock; this is in case not
    waitpid(viewer.pid, nullptr, 0);
  }
  const bool left = ddsbus::DdsTransport::Leave(std::move(bus), 5.0);
  if (own_server.running) {  // last: everyone else has left the domain
    kill(own_server.pid, SIGTERM);
    waitpid(own_server.pid, nullptr, 0);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  // What this process maps counts as unheld even when its participant is stuck in Fast DDS's
  // teardown (`left` false): the launcher then exits at the end without waiting for it, and what
  // that participant maps would outlive it. A rehearsal's 33-process set over --peers kept 72
  // entries so: one participant's segment and the port files of every peer, as the launcher's
  // own participant holds them; every process of the set had exited.
  const auto shm_left = shm::RemoveLeftovers(shm_before, 0.0, /*ignore_self=*/true);

  // The exit code tells the truth: the world's verdict on the run, or the process that failed.
  int code = 0;
  const bool interrupted = stop_requested.load();
  // Without the world here, its verdict is the final Clock's end reason: as this launcher saw it,
  // else as a member of this host logged it (a secure pair launcher-world that never
  // authenticated, or a final Clock the members took before this launcher's reader got it).
  if (world == nullptr && final_reason.empty())
    for (const auto& c : children)
      if (final_reason.empty()) final_reason = EndReasonInLog(c.log);
  const bool world_ok = world != nullptr
                            ? WIFEXITED(world->status) && WEXITSTATUS(world->status) == 0
                            : final_reason == "completed";
  const bool world_130 =
      world != nullptr && WIFEXITED(world->status) && WEXITSTATUS(world->status) == 130;
  if (first_failure.empty() && !world_ok && !(interrupted && (world_130 || world == nullptr)))
    first_failure =
        world != nullptr && LastLine(world->log).find("logger lost") != std::string::npos ? "logger"
                                                                                          : "world";
  if (first_failure == "world" && world == nullptr) {
    std::cerr << "vigil launch: the world (on another host) "
              << (final_reason.empty() ? "was lost before the run ended"
                                       : "ended the run: " + final_reason)
              << "\n";
    code = 1;
  } else if (!first_failure.empty()) {
    for (const auto& c : children) {
      if (c.name != first_failure) continue;
      std::cerr << "vigil launch: process " << c.name << " failed (" << Describe(c)
                << "): " << LastLine(c.log) << "\n  log: " << c.log << "\n";
    }
    if (first_failure != "world" && !world_ok && world != nullptr)
      std::cerr << "vigil launch: world: " << LastLine(world->log) << "\n";
    code = 1;
  } else if (interrupted) {
    code = 130;
  }
  nlohmann::json summary = {{"success", false}};
  pb::RecordingHeader header;
  if (std::filesystem::exists(vrec)) {
    try {
      const auto rec = io::ReadRecording(vrec);
      header = rec.header;
      const auto rspec = runsum::SpecOfRecording(rec, vrec);
      const auto metrics = runsum::MetricsOfRecording(rec, rspec);
      const runsum::Timing timing{wall, metrics.steps, runsum::SteppingSeconds(rec)};
      runsum::PrintSummary(std::cout, rspec, metrics, rec, timing);
      summary = runsum::SummaryJson(rspec, metrics, rec, timing);
      summary["success"] = code == 0 && rec.has_end && rec.end.reason() == "completed" &&
                           metrics.missed_deadlines == 0;
      std::cout << "recording: " << vrec << "\n";
    } catch (const std::exception& e) {
      std::cerr << "vigil launch: the recording is unreadable: " << e.what() << "\n";
      code = code ? code : 1;
    }
  } else if (logger_here) {
    std::cerr << "vigil launch: no recording was written (the logger did not start)\n";
    code = code ? code : 1;
  } else {
    std::cout << "recording: written by the logger on its host\n";
  }
  std::cout << "security: " << security.Describe() << "\n";
  const double cpu = cost_at_end.cpu_seconds - cost_at_start.cpu_seconds;
  const double switches = static_cast<double>(cost_at_end.context_switches) -
                          static_cast<double>(cost_at_start.context_switches);
  const double wakeups =
      static_cast<double>(cost_at_end.voluntary) - static_cast<double>(cost_at_start.voluntary);
  const double cost_steps = static_cast<double>(cost_last_step - cost_first_step);
  if (cost_steps > 0) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "lock-step cost:   %.2f ms CPU and %.1f context switches per step over this "
                  "host's %zu processes; start-up %.2f s\n",
                  1e3 * cpu / cost_steps, switches / cost_steps, children.size(), startup_seconds);
    std::cout << line;
  }
  if (!losses.empty()) std::cout << "processes lost and tolerated: " << losses.size() << "\n";
  for (const auto& l : losses) std::cout << "  " << l << "\n";
  if (!shm_left.empty())
    std::cerr << "vigil launch: " << shm_left.size()
              << " /dev/shm entries of this set are still in use by other processes\n";
  summary["startup_seconds"] = startup_seconds;
  summary["processes"] = children.size();
  summary["sensors_per_process"] = sim::SensorsPerProcess(spec);
  summary["sensors_per_process_automatic"] = spec.runtime.sensors_per_process == 0;
  if (cost_steps > 0) {
    const double steps = cost_steps;
    summary["lockstep_cost"] = {{"cpu_ms_per_step", 1e3 * cpu / steps},
                                {"context_switches_per_step", switches / steps},
                                {"voluntary_switches_per_step", wakeups / steps},
                                {"steps", cost_last_step - cost_first_step}};
  }
  summary["failed_process"] = first_failure;
  summary["interrupted"] = interrupted;
  summary["processes_lost"] = losses;
  summary["faults"] = spec.runtime.faults.size();
  summary["only"] = only;
  summary["discovery_server"] = discovery_server;
  summary["peers"] = peers;
  summary["shm_left"] = shm_left;
  summary["security"] = {{"enabled", security.enabled},
                         {"dir", security.dir},
                         {"created_for_this_run", security.created}};
  std::vector<std::pair<std::string, std::string>> cmds;
  for (const auto& c : children) cmds.emplace_back(c.name, CommandLine(c.argv));
  if (header.scenario_sha256().empty()) header.set_variant(sim::VariantName(spec.runtime.variant));
  runsum::WriteManifest(out_dir, scenario, header, cmds, summary);
  if (!json_path.empty()) out::WriteJson(json_path, summary);
  if (!left) {  // the launcher's participant is stuck in Fast DDS's teardown: do not wait for it
    std::cout.flush();
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}

}  // namespace
VIGIL_COMMAND("launch", "run a mission as a DDS process set, write a recording", &Launch);
}  // namespace vigil::cmd
