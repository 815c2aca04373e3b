#include "sim/pursuit/pursuit_runtime_mission.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace vigil::sim {

namespace {

constexpr double kEps = 1e-9;

const PursuitSetup& SetupOf(const MissionSpec& spec) {
  const auto* setup = spec.ConfigAs<PursuitSetup>();
  if (setup == nullptr)
    throw std::logic_error("the pursuit mission needs a PursuitSetup in MissionSpec::config");
  return *setup;
}

// Problem node of a scenario node id (0 = the base).
int ProblemNode(const MissionSpec& spec, const PursuitSetup& setup, std::int32_t id) {
  if (id == kBaseNode) return setup.problem.roads.base();
  return spec.StationaryIndex(static_cast<std::uint32_t>(id));
}

std::int32_t ScenarioId(const PursuitSetup& setup, int node) {
  if (node == setup.problem.roads.base()) return kBaseNode;
  return static_cast<std::int32_t>(setup.stationary_ids[static_cast<std::size_t>(node)]);
}

const char* EventText(pursuit::IntruderEvent::Kind kind) {
  switch (kind) {
    case pursuit::IntruderEvent::Kind::kEnter:
      return kIntruderEnter;
    case pursuit::IntruderEvent::Kind::kPass:
      return kIntruderPass;
    case pursuit::IntruderEvent::Kind::kCaptured:
      return kIntruderCaptured;
    case pursuit::IntruderEvent::Kind::kLost:
      return kIntruderLost;
  }
  return "";
}

class PursuitTruth : public GroundTruth {
 public:
  explicit PursuitTruth(const MissionSpec& spec)
      : spec_(spec),
        setup_(SetupOf(spec)),
        truth_(setup_.problem.roads, setup_.problem.intruder, spec.seed) {}

  void Step(const StepContext&, std::span<const Envelope> inbox, WorldState& w,
            Outbox& out) override {
    // Agents above a stationary agent (arrived, waiting or loitering) capture what passes there.
    std::vector<int> above;
    std::map<int, std::uint32_t> who;
    for (const auto& e : inbox) {
      const auto* s = std::get_if<AgentState>(&e.payload);
      if (s == nullptr || s->at <= 0) continue;
      const int node = ProblemNode(spec_, setup_, s->at);
      if (node < 0) continue;
      above.push_back(node);
      who.emplace(node, s->agent);
    }
    std::sort(above.begin(), above.end());
    for (const auto& ev : truth_.AdvanceTo(w.time, above)) {
      const std::int32_t id = ScenarioId(setup_, ev.node);
      const bool captured = ev.kind == pursuit::IntruderEvent::Kind::kCaptured;
      if (ev.kind == pursuit::IntruderEvent::Kind::kPass) {
        w.truth.push_back(static_cast<double>(id));
        w.truth.push_back(ev.time);
      }
      out.Publish(MissionEvent{EventKind::kMission, captured ? who[ev.node] : 0u, id, ev.time,
                               static_cast<double>(ev.intruder), 0.0, EventText(ev.kind)});
    }
  }

 private:
  const MissionSpec& spec_;
  const PursuitSetup& setup_;
  pursuit::IntruderTruth truth_;
};

class PursuitSensor : public SensorModel {
 public:
  explicit PursuitSensor(std::uint32_t id) : id_(static_cast<double>(id)) {}
  std::vector<double> Observe(const WorldState& w) override {
    std::vector<double> times;
    for (std::size_t i = 0; i + 1 < w.truth.size(); i += 2)
      if (w.truth[i] == id_) times.push_back(w.truth[i + 1]);
    return times;
  }

 private:
  double id_;
};

}  // namespace

PursuitRuntimeCoordinator::PursuitRuntimeCoordinator(const MissionSpec& spec)
    : spec_(spec),
      setup_(SetupOf(spec)),
      coordinator_(setup_.problem, setup_.config),
      latest_(static_cast<std::size_t>(setup_.problem.stationary_count())),
      answered_(static_cast<std::size_t>(setup_.problem.stationary_count()), -1.0) {
  coordinator_.KeepBelief(kBeliefPaths);
}

int PursuitRuntimeCoordinator::NodeOf(std::int32_t id) const {
  return ProblemNode(spec_, setup_, id);
}

std::int32_t PursuitRuntimeCoordinator::IdOf(int node) const { return ScenarioId(setup_, node); }

void PursuitRuntimeCoordinator::Observe(const Knowledge& k) {
  std::vector<pursuit::QueryAnswer> answers;
  for (const auto& r : k.reports) {
    const int node = NodeOf(static_cast<std::int32_t>(r.stationary));
    if (node < 0) continue;
    auto& latest = latest_[static_cast<std::size_t>(node)];
    for (double t : r.detections)
      if (!latest || t > *latest) latest = t;
    answered_[static_cast<std::size_t>(node)] =
        std::max(answered_[static_cast<std::size_t>(node)], r.query_time);
    answers.push_back({node, r.query_time, latest});
  }
  for (const auto& ev : k.events) {
    if (ev.kind != EventKind::kMission || ev.text != kIntruderCaptured) continue;
    const int node = NodeOf(ev.node);
    if (node >= 0) coordinator_.Captured(node, ev.time);
  }
  // A loiter that ends without a capture saw no pass: an empty query at its end.
  for (auto it = loiters_.begin(); it != loiters_.end();) {
    if (it->second.until > k.time + kEps) {
      ++it;
      continue;
    }
    const int node = it->second.node;
    answers.push_back({node, it->second.until, latest_[static_cast<std::size_t>(node)]});
    it = loiters_.erase(it);
  }
  coordinator_.Learn(answers, k.time);
}

std::vector<AgentCommand> PursuitRuntimeCoordinator::Decide(
    const Knowledge& k, const std::vector<std::uint32_t>& deciding) {
  const auto& p = setup_.problem;
  pursuit::TeamState st;
  st.time = k.time;
  for (std::size_t i = 0; i < spec_.stationary.size(); ++i) st.slack.push_back(k.Slack(i));
  std::vector<std::uint32_t> idle;
  for (const auto& m : spec_.mobile) {
    pursuit::AgentState a{p.roads.base(), k.time, false, 0.0};
    const auto it = k.agents.find(m.id);
    if (k.lost.count(m.id)) {
      a.arrival = std::numeric_limits<double>::infinity();  // lost: the team plans without it
    } else if (it != k.agents.end()) {
      const AgentState& s = it->second;
      a.fuel = s.fuel;
      if (const auto l = loiters_.find(m.id); l != loiters_.end()) {
        a.node = l->second.node;
        a.arrival = l->second.until;
        a.loitering = true;
      } else if (s.destination != kNoNode) {
        a.node = NodeOf(s.destination);
        a.arrival =
            k.time + (spec_.NodePosition(s.destination) - Point2(s.x, s.y)).norm() / m.speed;
      } else if (s.at != kNoNode) {
        a.node = NodeOf(s.at);
        // Decide only once the answer of the query made on arrival is relayed.
        const bool answered = s.at == kBaseNode ||
                              answered_[static_cast<std::size_t>(a.node)] >= s.arrival_time - kEps;
        if (!answered) a.arrival = k.time + spec_.runtime.step;
      } else {
        a.arrival = std::numeric_limits<double>::infinity();  // out of fuel in flight
      }
    }
    if (a.arrival <= k.time + kEps &&
        std::find(deciding.begin(), deciding.end(), m.id) != deciding.end())
      idle.push_back(m.id);
    st.agents.push_back(a);
  }
  if (idle.empty()) return {};
  const pursuit::PlanResult plan = coordinator_.Decide(st);
  std::vector<AgentCommand> commands;
  for (std::size_t j = 0; j < spec_.mobile.size(); ++j) {
    const std::uint32_t id = spec_.mobile[j].id;
    if (std::find(idle.begin(), idle.end(), id) == idle.end() || j >= plan.action.size()) continue;
    const int dest = plan.action[j];
    if (dest == pursuit::kKeep) continue;
    if (dest == st.agents[j].node) {  // loiter above it (no command: the agent stays)
      loiters_[id] = {k.time + p.loiter_dwell, dest};
      continue;
    }
    commands.push_back(AgentCommand{id, IdOf(dest), 0});
  }
  return commands;
}

PursuitBelief PursuitRuntimeCoordinator::Belief() const {
  PursuitBelief b;
  const pursuit::Detection& latest = coordinator_.authority().latest();
  if (latest.node >= 0) b.detection_node = IdOf(latest.node), b.detection_time = latest.time;
  b.paths_time = coordinator_.belief_time();
  const pursuit::PathSummary& s = coordinator_.belief();
  b.node_mass.assign(spec_.stationary.size(), 0.0);
  if (!s.generated) return b;
  if (s.origin_node >= 0) b.origin_node = IdOf(s.origin_node);
  b.origin_time = s.origin_time;
  b.path_count = s.path_count;
  b.truncated = s.truncated;
  for (const auto& p : s.top) {
    BeliefPath path{{}, p.probability};
    for (const int n : p.nodes) path.nodes.push_back(IdOf(n));
    b.paths.push_back(std::move(path));
  }
  for (std::size_t i = 0; i < spec_.stationary.size(); ++i) {
    const int node = NodeOf(static_cast<std::int32_t>(spec_.stationary[i].id));
    if (node >= 0 && static_cast<std::size_t>(node) < s.node_mass.size())
      b.node_mass[i] = s.node_mass[static_cast<std::size_t>(node)];
  }
  return b;
}

void PursuitRuntimeCoordinator::Report(const Knowledge&, Outbox& out) { out.Publish(Belief()); }

std::unique_ptr<Coordinator> PursuitRuntimeMission::MakeCoordinator(const MissionSpec& spec) const {
  return std::make_unique<PursuitRuntimeCoordinator>(spec);
}

std::unique_ptr<GroundTruth> PursuitRuntimeMission::MakeGroundTruth(const MissionSpec& spec) const {
  return std::make_unique<PursuitTruth>(spec);
}

std::unique_ptr<SensorModel> PursuitRuntimeMission::MakeSensorModel(const MissionSpec&,
                                                                    std::uint32_t id) const {
  return std::make_unique<PursuitSensor>(id);
}

Validation PursuitRuntimeMission::Validate(const MissionSpec& spec) const {
  const auto* setup = spec.ConfigAs<PursuitSetup>();
  if (setup == nullptr)
    return FieldError{"pursuit", "a pursuit section (the intruder model and the planner)", "none"};
  const auto& ids = setup->stationary_ids;
  if (ids.size() < spec.stationary.size() ||
      setup->problem.stationary_count() != static_cast<int>(spec.stationary.size()))
    return FieldError{"stationary", "the stationary agents of the pursuit problem",
                      std::to_string(spec.stationary.size()) + " entries"};
  for (std::size_t i = 0; i < spec.stationary.size(); ++i)
    if (ids[i] != spec.stationary[i].id)
      return FieldError{FieldPath("stationary", i, "id"), std::to_string(ids[i]),
                        std::to_string(spec.stationary[i].id)};
  if (!spec.has_base)
    return FieldError{"depots", "a base (is_base: true), where intruders are lost", "none"};
  for (const auto& m : spec.mobile)
    if (m.start_node != kBaseNode)
      return FieldError{"mobile", "every mobile agent starting at the base (3.36)",
                        "agent " + std::to_string(m.id) + " at " + std::to_string(m.start_node)};
  return std::nullopt;
}

}  // namespace vigil::sim
