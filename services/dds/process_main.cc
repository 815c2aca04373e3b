#include "services/dds/process_main.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "services/dds/dds_process.h"
#include "services/os/process_log.h"
#include "services/os/scoped_interrupt.h"

namespace vigil::ddsbus {

namespace {

void Usage(sim::Role role) {
  std::cerr << "usage: vigil-" << sim::RoleName(role)
            << " [--domain N] [--profile FILE] [--discovery-timeout S] [--run-id ID] [--lease S]"
               " [--participant-id N] [--log-level LEVEL] [--security DIR] [--peers ADDR,...]"
               " [--leave-silently 1]"
               " [--external NAME]";
  switch (role) {
    case sim::Role::kWorld:
      std::cerr
          << " --scenario FILE [--variant central|decentralized] [--mission-time T] [--rate HZ]"
             " [--fault STEP:PARTICIPANT:KIND[:SECONDS] ...]";
      break;
    case sim::Role::kSensor:
      std::cerr << " --ids ID[,ID...] [--join 1]";
      break;
    case sim::Role::kAgent:
      std::cerr << " --id ID [--join 1]";
      break;
    case sim::Role::kLogger:
      std::cerr << " --out RUN.vrec [--resume 1]";
      break;
    case sim::Role::kPlanner:
      break;
  }
  std::cerr
      << "\n(one participant of a vigil process set; `vigil launch` starts them all;\n"
         " --join 1: take up a place in a running set; --resume 1: a respawned logger\n"
         " appends to RUN.vrec what its predecessor missed; --security DIR: join a secure\n"
         " set with DIR's files (vigil security init); --peers: the IPv4 addresses of the\n"
         " hosts of a set spread over several (docs/hosts.md); --external: a participant of the\n"
         " plan that the user runs (vigil launch --external); LEVEL: "
      << proclog::LevelNames() << ", default info)\n";
}

bool Number(const std::string& text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return !text.empty() && end != nullptr && *end == '\0';
}

}  // namespace

int ProcessMain(int argc, char** argv, sim::Role role) {
  ProcessOptions o;
  std::vector<std::uint32_t> ids;
  auto level = spdlog::level::info;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      Usage(role);
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "vigil-" << sim::RoleName(role) << ": " << flag
                << " needs a value (or is unknown)\n";
      Usage(role);
      return 2;
    }
    const std::string v = argv[++i];
    double x = 0;
    bool ok = true;
    if (flag == "--domain")
      ok = Number(v, &x), o.domain = static_cast<int>(x);
    else if (flag == "--profile")
      o.profile = v;
    else if (flag == "--discovery-timeout")
      ok = Number(v, &o.discovery_timeout);
    else if (flag == "--scenario" && role == sim::Role::kWorld)
      o.scenario = v;
    else if (flag == "--variant" && role == sim::Role::kWorld)
      o.variant = v;
    else if (flag == "--mission-time" && role == sim::Role::kWorld)
      ok = Number(v, &o.mission_time);
    else if (flag == "--rate" && role == sim::Role::kWorld)
      ok = Number(v, &o.rate_hz);
    else if (flag == "--out" && role == sim::Role::kLogger)
      o.out = v;
    else if (flag == "--log-level") {
      const auto parsed = proclog::ParseLevel(v);
      if (!parsed) {
        std::cerr << "vigil-" << sim::RoleName(role) << ": --log-level: expected "
                  << proclog::LevelNames() << ", got '" << v << "'\n";
        return 2;
      }
      level = *parsed;
    } else if (flag == "--security")
      o.security_dir = v;
    else if (flag == "--run-id")
      o.run_id = v;
    else if (flag == "--peers") {
      std::stringstream ss(v);
      std::string peer;
      while (std::getline(ss, peer, ','))
        if (!peer.empty()) o.peers.push_back(peer);
    } else if (flag == "--external")
      o.external.push_back(v);
    else if (flag == "--participant-id")
      ok = Number(v, &x) && x >= 0 && x < 64, o.participant_id = static_cast<int>(x);
    else if (flag == "--leave-silently")
      o.leave_silently = v == "1" || v == "true";
    else if (flag == "--lease")
      ok = Number(v, &o.lease) && o.lease >= 0;
    else if (flag == "--fault" && role == sim::Role::kWorld)
      o.faults.push_back(v);
    else if (flag == "--join" && (role == sim::Role::kAgent || role == sim::Role::kSensor))
      o.join = v == "1" || v == "true";
    else if (flag == "--resume" && role == sim::Role::kLogger)
      o.resume = v == "1" || v == "true";
    else if ((flag == "--id" && role == sim::Role::kAgent) ||
             (flag == "--ids" && role == sim::Role::kSensor)) {
      std::stringstream ss(v);
      std::string part;
      while (ok && std::getline(ss, part, ','))
        ok = Number(part, &x) && x >= 1, ids.push_back(static_cast<std::uint32_t>(x));
    } else {
      std::cerr << "vigil-" << sim::RoleName(role) << ": unknown option " << flag << "\n";
      Usage(role);
      return 2;
    }
    if (!ok) {
      std::cerr << "vigil-" << sim::RoleName(role) << ": " << flag << ": expected a number, got '"
                << v << "'\n";
      return 2;
    }
  }
  const bool needs_ids = role == sim::Role::kAgent || role == sim::Role::kSensor;
  if ((role == sim::Role::kWorld && o.scenario.empty()) || (needs_ids && ids.empty()) ||
      (role == sim::Role::kLogger && o.out.empty())) {
    std::cerr << "vigil-" << sim::RoleName(role) << ": a required option is missing\n";
    Usage(role);
    return 2;
  }
  const std::string program = std::string("vigil-") + sim::RoleName(role);
  proclog::SetUp(program, role == sim::Role::kWorld ? "" : sim::ParticipantName(role, ids), level);
  // Every loop polls the flag; a second signal must not kill the process before it left the
  // domain (a killed participant's ports keep newcomers from being discovered, docs/runtime.md).
  ScopedInterrupt interrupt(ScopedInterrupt::Second::kIgnored);
  std::unique_ptr<DdsTransport> transport;
  int rc = 1;
  try {
    rc = role == sim::Role::kWorld ? RunWorld(o, &transport) : RunMember(role, ids, o, &transport);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    rc = 1;
  }
  if (o.leave_silently && rc == 0 && transport) {
    // The run's work is written and the final samples were given their time to be acknowledged;
    // vigil launch removes what the participant leaves in /dev/shm.
    std::fflush(nullptr);
    std::_Exit(rc);
  }
  if (!DdsTransport::Leave(std::move(transport), 5.0)) {
    std::fflush(nullptr);
    std::_Exit(rc);  // the run's work is written; only Fast DDS's teardown is stuck
  }
  return rc;
}

}  // namespace vigil::ddsbus
