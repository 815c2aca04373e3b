// `vigil view`: a web page that shows a mission, live or from a recording (docs/view.md).
//   vigil view --domain N [--port P]   a DDS observer of the running set on domain N: a late
//                                      joiner with best-effort readers, never in the lock-step
//   vigil view RUN.vrec [--port P]     the same page over a recording: play, pause, speed, seek
// Serves http://127.0.0.1:P/ until Ctrl-C (or, with --exit-when-done, until the run ended).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "services/dds/dds_process.h"
#include "services/dds/dds_transport.h"
#include "services/dds/endpoints.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/io/record_codec.h"
#include "services/io/recording.h"
#include "services/os/scoped_interrupt.h"
#include "services/security/participant_files.h"
#include "services/security/security_check.h"
#include "services/view/mission_view.h"
#include "services/view/view_server.h"
#include "tools/common/cli.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/command.h"
#include "tools/vigil/launch_process.h"

namespace vigil::cmd {
namespace {

using SteadyClock = std::chrono::steady_clock;
constexpr auto kFramePeriod = std::chrono::milliseconds(40);  // 25 frames/s at most

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A recording's samples, step by step, and where the replay is.
class Player {
 public:
  Player(const io::Recording& rec, const std::string& path)
      : spec_(runsum::SpecOfRecording(rec, path)) {
    for (const auto& r : rec.records) {
      sim::Envelope e;
      if (!io::FromRecord(r, &e)) continue;
      if (e.step >= steps_.size()) steps_.resize(e.step + 1);
      steps_[e.step].push_back(std::move(e));
    }
    Rebuild(0);
  }
  const sim::MissionSpec& spec() const { return spec_; }

  nlohmann::json Control(const std::string& action, double value) {
    std::lock_guard<std::mutex> lock(mu_);
    if (action == "play") {
      if (next_ >= steps_.size()) Rebuild(0);
      playing_ = true;
    } else if (action == "pause") {
      playing_ = false;
    } else if (action == "speed" && value > 0 && value <= 1000) {
      speed_ = value;
    } else if (action == "seek" && value >= 0) {
      Rebuild(std::min<std::size_t>(static_cast<std::size_t>(value) + 1, steps_.size()));
    } else if (!action.empty()) {
      return {{"error", "action: expected play, pause, speed (0 < value <= 1000) or seek (step)"}};
    }
    return StateLocked();
  }

  /// Advances by `wall_seconds` of wall clock at the replay's speed; the frame to show.
  nlohmann::json Tick(double wall_seconds) {
    std::lock_guard<std::mutex> lock(mu_);
    if (playing_) {
      owed_ += wall_seconds * speed_ / spec_.runtime.step;
      while (owed_ >= 1.0 && next_ < steps_.size()) Apply(), owed_ -= 1.0;
      if (next_ >= steps_.size()) playing_ = false, owed_ = 0;
    }
    auto f = view_->Frame();
    f["player"] = StateLocked();
    f["live"] = false;
    return f;
  }
  nlohmann::json Map() {
    std::lock_guard<std::mutex> lock(mu_);
    auto m = view_->Map();
    m["steps"] = steps_.empty() ? 0 : steps_.size() - 1;  // what was recorded
    return m;
  }
  bool done() {
    std::lock_guard<std::mutex> lock(mu_);
    return next_ >= steps_.size();
  }

 private:
  void Apply() {
    for (const auto& e : steps_[next_]) view_->Add(e);
    ++next_;
  }
  // The view after the first `upto` steps.
  void Rebuild(std::size_t upto) {
    view_ = std::make_unique<view::MissionView>(spec_);
    next_ = 0;
    owed_ = 0;
    while (next_ < upto) Apply();
  }
  nlohmann::json StateLocked() const {
    return {{"playing", playing_},
            {"speed", speed_},
            {"step", next_ == 0 ? 0 : next_ - 1},
            {"steps", steps_.empty() ? 0 : steps_.size() - 1}};
  }
  sim::MissionSpec spec_;
  std::vector<std::vector<sim::Envelope>> steps_;
  std::unique_ptr<view::MissionView> view_;
  std::mutex mu_;
  bool playing_ = true;
  double speed_ = 1.0;  // times real time
  double owed_ = 0.0;   // steps due but not applied yet
  std::size_t next_ = 0;
};

std::string WebRoot(const std::string& given) {
  if (!given.empty()) return given;
  return ExeDir() +
         "/../services/view/web";  // copied there by the build (services/view/CMakeLists.txt)
}

void Serve(view::ViewServer& server, int port) {
  std::string why;
  if (!server.Start(port, &why)) throw cli::UsageError("--port: " + why);
  std::cout << "vigil view: http://127.0.0.1:" << server.port() << "/" << std::endl;
}

int Replay(const std::string& path, int port, const std::string& web, bool exit_when_done) {
  const auto rec = io::ReadRecording(path);
  Player player(rec, path);
  view::ViewServer server(WebRoot(web));
  server.SetMap(player.Map());
  server.SetFrame(player.Tick(0));
  server.SetControl([&](const std::string& a, double v) { return player.Control(a, v); });
  Serve(server, port);
  const ScopedInterrupt interrupt(ScopedInterrupt::Second::kKills);
  auto last = SteadyClock::now();
  while (!ScopedInterrupt::flag()->load()) {
    std::this_thread::sleep_for(kFramePeriod);
    const auto now = SteadyClock::now();
    server.SetFrame(player.Tick(std::chrono::duration<double>(now - last).count()));
    last = now;
    if (exit_when_done && player.done()) break;
  }
  server.Stop();
  return 0;
}

int Live(int domain, int port, const std::string& profile, const std::string& security_dir,
         const std::string& web, bool exit_when_done, double wait_seconds) {
  ddsbus::DdsTransport::Properties props;
  if (!security_dir.empty()) {
    const auto files = security::FilesFor(security_dir, ddsbus::kObserver);
    if (const auto problem = security::CheckParticipant(files, ddsbus::kObserver))
      throw cli::UsageError("--security: " + problem->Message());
    props = security::SecurityProperties(files);
  }
  auto bus =
      std::make_unique<ddsbus::DdsTransport>(domain, ddsbus::kObserver, profile, 0.0, -1, props);
  bus->SubscribeConfig();
  const ScopedInterrupt interrupt(ScopedInterrupt::Second::kKills);
  const auto& stop = *ScopedInterrupt::flag();
  std::cerr << "vigil view: waiting for a set on domain " << domain << "\n";
  ddsbus::RunConfig config;
  if (!bus->Wait(
          [&](ddsbus::Received& rx) {
            if (rx.configs.empty()) return false;
            config = rx.configs.begin()->second;  // the oldest run on the domain
            return true;
          },
          wait_seconds, &stop)) {
    ddsbus::DdsTransport::Leave(std::move(bus), 5.0);
    if (stop) return 130;
    throw cli::UsageError("no set announced a mission on domain " + std::to_string(domain) +
                          " within " + std::to_string(static_cast<int>(wait_seconds)) + " s");
  }
  sim::MissionSpec spec;
  try {
    spec = ddsbus::SpecOfConfig(config);
  } catch (const std::exception&) {
    ddsbus::DdsTransport::Leave(std::move(bus), 5.0);  // leave before the error is reported
    throw;
  }
  view::MissionView mission(spec);
  std::vector<sim::Topic> all;
  for (int t = 0; t < sim::kTopicCount; ++t) all.push_back(static_cast<sim::Topic>(t));
  bus->SetReaderProfile("vigil_observer_reader");
  bus->CreateEndpoints({}, all);
  view::ViewServer server(WebRoot(web));
  server.SetMap(mission.Map());
  Serve(server, port);
  std::cerr << "vigil view: observing run " << config.run_id << "\n";
  bool ended = false;
  std::int64_t ended_at = 0;
  while (!stop) {
    std::this_thread::sleep_for(kFramePeriod);
    bus->With([&](ddsbus::Received& rx) {
      for (auto& [step, samples] : rx.by_step)
        for (const auto& e : samples) {
          mission.Add(e);
          if (const auto* c = std::get_if<sim::Clock>(&e.payload); c && c->final) ended = true;
        }
      rx.by_step.clear();
    });
    auto frame = mission.Frame();
    frame["live"] = true;
    frame["ended"] = ended;
    server.SetFrame(std::move(frame));
    if (ended && ended_at == 0) ended_at = NowNs();
    // Let the page show the last frame for a second before leaving.
    if (exit_when_done && ended && NowNs() - ended_at > 1'000'000'000) break;
  }
  server.Stop();
  if (!ddsbus::DdsTransport::Leave(std::move(bus), 5.0)) {
    std::cout.flush();
    std::_Exit(0);
  }
  return stop && !ended ? 130 : 0;
}

int View(const std::vector<std::string>& args) {
  cli::ArgParser p("vigil view", "watch a mission in a web page: a running set, or a recording");
  std::string recording, profile, security_dir, web;
  int domain = -1, port = 8765;
  double wait = 60;
  bool exit_when_done = false;
  p.Positional("RUN.vrec", "a recording to replay (instead of --domain)", &recording, false);
  p.Option("domain", "the DDS domain of a running set to watch", &domain);
  p.Option("port", "serve the page on 127.0.0.1:PORT (0 = any free port)", &port);
  p.Option("profile", "Fast DDS XML profile (default: the one built next to the executables)",
           &profile);
  p.Option("security",
           "a secure set's security directory: join with its observer certificate (read-only "
           "by its permissions)",
           &security_dir);
  p.Option("wait", "seconds to wait for a set to announce its mission", &wait);
  p.Option("web", "directory of the page (default: the one built next to vigil)", &web);
  p.Switch("exit-when-done", "exit once the run (or the replay) has ended", &exit_when_done);
  p.Parse(args);
  if (port < 0 || port > 65535) throw cli::UsageError("--port: expected 0..65535");
  if (recording.empty() == (domain < 0))
    throw cli::UsageError("give either a recording (RUN.vrec) or --domain N");
  if (!recording.empty()) return Replay(recording, port, web, exit_when_done);
  if (domain > 232) throw cli::UsageError("--domain: expected 0..232");
  if (profile.empty()) profile = ExeDir() + "/../services/bin/vigil.xml";
  io::RequireXmlFile(profile);
  return Live(domain, port, profile, security_dir, web, exit_when_done, wait);
}

}  // namespace
VIGIL_COMMAND("view", "watch a mission in a web page, live from a set or from a recording", &View);
}  // namespace vigil::cmd
