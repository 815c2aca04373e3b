#include "sim/pursuit/pursuit_mission.h"

#include <algorithm>
#include <cmath>

#include "sim/monte_carlo.h"

namespace vigil::sim {

using namespace vigil::pursuit;

PursuitTeam::PursuitTeam(const PursuitProblem& problem)
    : problem_(problem),
      state_(InitialState(problem)),
      idle_integral_(static_cast<std::size_t>(problem.stationary_count()), 0.0),
      idle_max_(static_cast<std::size_t>(problem.stationary_count()), 0.0) {}

std::vector<int> PursuitTeam::Step(const TeamAction& action, double t_stop) {
  static const InterceptionModel kNoIntruderKnowledge;
  StepOutcome out = ApplyStep(problem_, state_, action, kNoIntruderKnowledge);
  const double dt = std::min(out.next.time, t_stop) - state_.time;
  std::vector<int> loitered;
  for (const auto& a : out.next.agents) {
    if (a.loitering && !problem_.roads.IsBase(a.node)) loitered.push_back(a.node);
  }
  for (int i = 0; i < problem_.stationary_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (std::find(loitered.begin(), loitered.end(), i) != loitered.end()) continue;
    const double x0 = state_.slack[k];
    overdue_ += OverdueIntegral(x0, dt);
    const double idle0 = problem_.deadlines[k] - x0;
    idle_integral_[k] += idle0 * dt + 0.5 * dt * dt;
    idle_max_[k] = std::max(idle_max_[k], idle0 + dt);
  }
  for (std::size_t j = 0; j < out.next.agents.size(); ++j) {
    const auto& a = out.next.agents[j];
    const bool grounded = a.loitering && problem_.roads.IsBase(a.node);
    if (grounded) continue;
    airborne_ += dt;
    fuel_ += problem_.agents[j].consumption * dt;
  }
  state_ = std::move(out.next);
  return loitered;
}

std::vector<int> PursuitTeam::ArrivedNodes() const {
  std::vector<int> nodes;
  for (int j = 0; j < problem_.agent_count(); ++j) {
    const auto& a = state_.agents[static_cast<std::size_t>(j)];
    if (IsIdle(state_, j) && !problem_.roads.IsBase(a.node)) nodes.push_back(a.node);
  }
  return nodes;
}

void PursuitTeam::FillMetrics(PursuitMetrics* m) const {
  const double horizon = std::min(state_.time, problem_.mission_time);
  m->missed_deadline_integral = overdue_;
  m->idleness_mean.clear();
  for (double v : idle_integral_) m->idleness_mean.push_back(horizon > 0.0 ? v / horizon : 0.0);
  m->idleness_max = idle_max_;
  m->fuel_used = fuel_;
  m->airborne_time = airborne_;
}

PursuitCoordinator::PursuitCoordinator(const PursuitProblem& problem,
                                       const PursuitMissionConfig& config)
    : problem_(problem), config_(config), authority_(problem.stale_time) {}

PlanResult PursuitCoordinator::Decide(const TeamState& state) {
  PlanRequest request;
  request.state = state;
  request.latest = authority_.latest();
  request.empty_queries = authority_.empty_queries();
  request.belief_paths = belief_paths_;
  const PlanOptions options{
      config_.planner,
      DeriveSeed(config_.seed, 0x9a11e5ULL + static_cast<std::uint64_t>(decisions_))};
  ++decisions_;
  StopCondition stop;
  if (config_.planner_work_limit > 0) stop = StopCondition::AfterWork(config_.planner_work_limit);
  if (config_.planner_seconds > 0.0)
    stop = StopCondition::AnyOf({stop, StopCondition::AfterSeconds(config_.planner_seconds)});
  PlanResult result = planner_.Solve({problem_, request}, options, stop);
  if (config_.on_decision) config_.on_decision(request, result);
  if (belief_paths_ > 0) belief_ = result.belief, belief_time_ = state.time;
  return result;
}

PursuitMissionResult RunPursuitMission(const PursuitProblem& problem,
                                       const PursuitMissionConfig& config) {
  PursuitMissionResult result;
  PursuitWorld world(problem, config.seed);
  PursuitTeam team(problem);
  PursuitCoordinator coordinator(problem, config);
  std::vector<double> seconds;
  // The first intruder enters at time 0, before the first decision.
  auto record = [&](std::vector<IntruderEvent> events) {
    for (const auto& e : events) {
      if (e.kind == IntruderEvent::Kind::kCaptured) coordinator.Captured(e.node, e.time);
    }
    if (config.keep_trace) result.events.insert(result.events.end(), events.begin(), events.end());
  };
  record(world.Advance(0.0, {}));
  while (team.state().time < problem.mission_time &&
         coordinator.decisions() < config.max_decisions) {
    // Lines 5-6: paths and the team's action from what the authority knows.
    const PlanResult plan = coordinator.Decide(team.state());
    seconds.push_back(plan.stats.wall_seconds);
    if (plan.status == SolveStatus::kStopped) ++result.metrics.planner_stopped;
    if (config.keep_trace) {
      result.decisions.push_back({team.state().time, plan.action, plan.stats.wall_seconds,
                                  plan.status, plan.intruder_paths,
                                  coordinator.authority().latest()});
    }
    // Line 7: the agents fly; the world moves the intruders meanwhile.
    const std::vector<int> loitered = team.Step(plan.action, problem.mission_time);
    const double now = std::min(team.state().time, problem.mission_time);
    record(world.Advance(now, loitered));
    if (team.state().time >= problem.mission_time) break;
    // Lines 9-18: arriving agents query the stationary agents below them.
    std::vector<QueryAnswer> answers;
    for (int node : team.ArrivedNodes()) answers.push_back(world.Query(node, now));
    coordinator.Learn(answers, now);
  }
  PursuitMetrics& m = result.metrics;
  team.FillMetrics(&m);
  const auto& truth = world.truth();
  m.intruders = truth.entered();
  m.captured = truth.captured();
  m.lost = truth.lost();
  m.capture_index = m.intruders > 0 ? static_cast<double>(m.captured - m.lost) / m.intruders : 0.0;
  m.decisions = coordinator.decisions();
  m.planner_seconds_median = Quantile(seconds, 0.5);
  m.planner_seconds_p95 = Quantile(seconds, 0.95);
  m.planner_seconds_max = seconds.empty() ? 0.0 : *std::max_element(seconds.begin(), seconds.end());
  return result;
}

}  // namespace vigil::sim
