#include "core/pursuit/pursuit_problem.h"

#include <algorithm>
#include <cmath>

namespace vigil::pursuit {

bool PursuitProblem::FuelModelled() const {
  return std::any_of(agents.begin(), agents.end(),
                     [](const MobileAgentSpec& a) { return a.fuel_capacity > 0.0; });
}

double PursuitProblem::LongestLeg() const {
  double longest = loiter_dwell;
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& a : agents) slowest = std::min(slowest, a.speed);
  for (int i = 0; i <= roads.base(); ++i) {  // agents never fly to a junction
    for (int j = 0; j <= roads.base(); ++j)
      longest = std::max(longest, roads.Flight(i, j) / slowest);
  }
  return longest;
}

Validation PursuitProblem::Validate() const {
  const int n = stationary_count();
  if (n < 1) return FieldError{"stationary", "at least one stationary agent", "none"};
  if (static_cast<int>(deadlines.size()) != n)
    return FieldError{"stationary", "one deadline per stationary agent", ""};
  for (int i = 0; i < n; ++i) {
    const double r = deadlines[static_cast<std::size_t>(i)];
    if (!(r > 0.0) || !std::isfinite(r)) {
      return FieldError{FieldPath("stationary", static_cast<std::size_t>(i), "deadline"),
                        "a number > 0", PrintNumber(r)};
    }
  }
  for (int i = 0; i <= n; ++i) {
    for (int j = i + 1; j <= n; ++j) {
      if (roads.Flight(i, j) > 0.0) continue;
      const std::string who =
          j == n ? "the base" : FieldPath("stationary", static_cast<std::size_t>(j), "position");
      return FieldError{FieldPath("stationary", static_cast<std::size_t>(i), "position"),
                        "a position distinct from " + who, "the same point"};
    }
  }
  if (agents.empty()) return FieldError{"mobile", "at least one mobile agent", "none"};
  if (agent_count() > n) {
    return FieldError{
        "mobile", "at most as many mobile agents as stationary agents (" + std::to_string(n) + ")",
        std::to_string(agent_count())};
  }
  for (std::size_t j = 0; j < agents.size(); ++j) {
    const auto& a = agents[j];
    if (!(a.speed > 0.0) || !std::isfinite(a.speed))
      return FieldError{FieldPath("mobile", j, "speed"), "a number > 0", PrintNumber(a.speed)};
    if (!(a.fuel_capacity >= 0.0) || !std::isfinite(a.fuel_capacity)) {
      return FieldError{FieldPath("mobile", j, "fuel_capacity"), "a number >= 0",
                        PrintNumber(a.fuel_capacity)};
    }
    if (!(a.consumption >= 0.0) || !std::isfinite(a.consumption)) {
      return FieldError{FieldPath("mobile", j, "consumption_rate"), "a number >= 0",
                        PrintNumber(a.consumption)};
    }
  }
  if (auto e = roads.Validate()) return e;
  if (auto e = intruder.Validate(roads)) return e;
  auto positive = [](const char* field, double v) -> Validation {
    if (!(v > 0.0) || !std::isfinite(v)) return FieldError{field, "a number > 0", PrintNumber(v)};
    return std::nullopt;
  };
  if (auto e = positive("pursuit.mission_time", mission_time)) return e;
  if (auto e = positive("pursuit.search_depth", search_depth)) return e;
  if (auto e = positive("pursuit.beta", beta)) return e;
  if (auto e = positive("pursuit.gamma", gamma)) return e;
  if (auto e = positive("pursuit.loiter_dwell", loiter_dwell)) return e;
  if (auto e = positive("pursuit.stale_time", stale_time)) return e;
  if (local_search_init < 1)
    return FieldError{"pursuit.local_search_init", "an integer >= 1",
                      std::to_string(local_search_init)};
  if (local_search_iter < 0)
    return FieldError{"pursuit.local_search_iter", "an integer >= 0",
                      std::to_string(local_search_iter)};
  return std::nullopt;
}

double SeedStaleTime(const RoadNetwork& roads, const SpeedDistribution& speed) {
  double farthest = 0.0;
  for (int i = 0; i < roads.stationary_count(); ++i) {
    for (int j = i + 1; j < roads.stationary_count(); ++j) {
      const double d = roads.RoadDistance(i, j);
      if (std::isfinite(d)) farthest = std::max(farthest, d);
    }
  }
  return 0.5 * farthest / speed.mean();
}

TeamState InitialState(const PursuitProblem& problem) {
  TeamState s;
  s.time = 0.0;
  for (const auto& a : problem.agents) {
    const int node = a.start_node < 0 ? problem.roads.base() : a.start_node;
    s.agents.push_back({node, 0.0, false, a.initial_fuel > 0.0 ? a.initial_fuel : a.fuel_capacity});
  }
  s.slack = problem.deadlines;
  return s;
}

double OverdueIntegral(double x0, double dt) {
  if (dt <= 0.0 || x0 >= dt) return 0.0;
  if (x0 >= 0.0) return 0.5 * (dt - x0) * (dt - x0);
  return dt * (-x0) + 0.5 * dt * dt;
}

StepOutcome ApplyStep(const PursuitProblem& problem, const TeamState& state,
                      const TeamAction& action, const InterceptionModel& interception,
                      double cost_until) {
  StepOutcome out;
  ApplyStepInto(problem, state, action, interception, cost_until, out);
  return out;
}

void ApplyStepInto(const PursuitProblem& problem, const TeamState& state, const TeamAction& action,
                   const InterceptionModel& interception, double cost_until, StepOutcome& out,
                   CaptureMemo* memo) {
  out.feasible = true;
  TeamState& next = out.next;
  next.agents = state.agents;
  const bool fuel = problem.FuelModelled();
  const int base = problem.roads.base();
  for (std::size_t j = 0; j < next.agents.size(); ++j) {
    AgentState& a = next.agents[j];
    const int dest = action[j];
    if (dest == kKeep || !IsIdle(state, static_cast<int>(j))) continue;
    const auto& spec = problem.agents[j];
    double duration;
    if (dest == a.node) {
      duration = problem.loiter_dwell;
      a.loitering = true;
      // (3.40): no fuel is burnt while waiting at the base.
      if (fuel && a.node != base) a.fuel -= spec.consumption * duration;
    } else {
      duration = problem.roads.Flight(a.node, dest) / spec.speed;
      a.loitering = false;
      a.node = dest;
      if (fuel) a.fuel -= spec.consumption * duration;
    }
    a.arrival = state.time + duration;
    if (fuel && spec.fuel_capacity > 0.0 && a.fuel < -kTimeEps) out.feasible = false;
  }
  double t_next = std::numeric_limits<double>::infinity();
  for (const auto& a : next.agents) t_next = std::min(t_next, a.arrival);
  next.time = t_next;
  const double dt = t_next - state.time;
  const double t_cost = std::min(t_next, std::max(cost_until, state.time));
  const double dt_cost = t_cost - state.time;
  thread_local std::vector<int> loitered;
  loitered.clear();
  for (const auto& a : next.agents) {
    if (a.loitering && a.node != base) loitered.push_back(a.node);
  }
  const int n = problem.stationary_count();
  next.slack.resize(static_cast<std::size_t>(n));
  double overdue = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x0 = state.slack[static_cast<std::size_t>(i)];
    if (std::find(loitered.begin(), loitered.end(), i) != loitered.end()) {
      next.slack[static_cast<std::size_t>(i)] = problem.deadlines[static_cast<std::size_t>(i)];
    } else {
      overdue += OverdueIntegral(x0, dt_cost);
      next.slack[static_cast<std::size_t>(i)] = x0 - dt;
    }
  }
  for (std::size_t j = 0; j < next.agents.size(); ++j) {
    AgentState& a = next.agents[j];
    if (a.arrival > t_next + kTimeEps) continue;
    if (a.node == base) {
      if (fuel) a.fuel = problem.agents[j].fuel_capacity;
    } else {
      next.slack[static_cast<std::size_t>(a.node)] =
          problem.deadlines[static_cast<std::size_t>(a.node)];
    }
  }
  out.capture_probability = memo != nullptr
                                ? memo->CaptureProbability(loitered, state.time, t_cost)
                                : interception.CaptureProbability(loitered, state.time, t_cost);
  out.overdue_integral = overdue;
  out.cost = problem.beta * dt_cost * (1.0 - out.capture_probability) + problem.gamma / n * overdue;
}

std::vector<TeamAction> TeamActions(const PursuitProblem& problem, const TeamState& state) {
  std::vector<TeamAction> actions;
  actions.resize(TeamActionsInto(problem, state, actions));
  return actions;
}

namespace {

// Idle agents k.. of `idle` choose their destinations; complete actions go to buffer[count++].
struct ActionEnumerator {
  int n, base;
  bool fuel;
  const std::vector<int>& idle;
  std::vector<char>& taken;
  TeamAction& current;
  std::vector<TeamAction>& buffer;
  std::size_t count = 0;

  void Run(std::size_t k) {
    if (k == idle.size()) {
      if (count == buffer.size()) buffer.emplace_back();
      buffer[count++] = current;  // assignment reuses the element's capacity
      return;
    }
    const auto j = static_cast<std::size_t>(idle[k]);
    for (int dest = 0; dest <= n; ++dest) {
      if (dest == base) {
        if (!fuel) continue;
      } else if (taken[static_cast<std::size_t>(dest)]) {
        continue;
      }
      current[j] = dest;
      if (dest != base) taken[static_cast<std::size_t>(dest)] = 1;
      Run(k + 1);
      if (dest != base) taken[static_cast<std::size_t>(dest)] = 0;
    }
    current[j] = kKeep;
  }
};

}  // namespace

std::size_t TeamActionsInto(const PursuitProblem& problem, const TeamState& state,
                            std::vector<TeamAction>& buffer) {
  const int m = problem.agent_count();
  const int n = problem.stationary_count();
  const int base = problem.roads.base();
  thread_local std::vector<char> taken;
  thread_local std::vector<int> idle;
  thread_local TeamAction current;
  taken.assign(static_cast<std::size_t>(n + 1), 0);
  idle.clear();
  for (int j = 0; j < m; ++j) {
    if (IsIdle(state, j)) {
      idle.push_back(j);
    } else if (state.agents[static_cast<std::size_t>(j)].node != base) {
      taken[static_cast<std::size_t>(state.agents[static_cast<std::size_t>(j)].node)] = 1;
    }
  }
  current.assign(static_cast<std::size_t>(m), kKeep);
  ActionEnumerator e{n, base, problem.FuelModelled(), idle, taken, current, buffer};
  e.Run(0);
  return e.count;
}

}  // namespace vigil::pursuit
