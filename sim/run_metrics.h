#pragma once
/// \file
/// The metrics of a run, computed from its samples (live, or read back from a recording): missed
/// deadlines, worst slack, per-stationary-agent idleness (time since the last visit, sampled every
/// step: mean and max, as patrolling_sim reports it), visits, fuel used, refuels.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/envelope.h"
#include "sim/mission_spec.h"
#include "sim/sensing/sensing_config.h"

namespace vigil::sim {

struct StationaryMetrics {
  std::uint32_t id = 0;
  std::uint32_t visits = 0;
  double idle_mean = 0.0, idle_max = 0.0;
  double worst_slack = 0.0;
  std::uint32_t missed = 0;
};

struct AgentMetrics {
  std::uint32_t id = 0;
  double fuel_used = 0.0, distance = 0.0;
  double fuel_bought = 0.0;  ///< at depots and the base
  double fuel_cost = 0.0;    ///< paid at priced depots (§3.2)
  std::uint32_t refuels = 0;
  bool out_of_fuel = false;
};

/// One fuel purchase at a priced depot (MissionEvent kPurchase).
struct Purchase {
  double time = 0.0;
  std::uint32_t agent = 0;
  std::int32_t node = 0;  ///< DepotNode(depot id)
  double amount = 0.0, cost = 0.0;
};

/// The sensing mission's score of one site (docs/sensing.md): every epoch whose readings an agent
/// collected, classified as the planner does (fused, against the site's threshold) and compared
/// with the world's truth.
struct SensingMetrics {
  std::uint32_t id = 0;
  std::uint64_t absent = 0, false_alarms = 0;  ///< epochs the object was elsewhere; said present
  std::uint64_t present = 0, missed = 0;       ///< epochs the object was there; said absent
  std::uint64_t detections = 0;                ///< present and said present
  double age_sum = 0.0;  ///< Σ over detections: collection (query) time - epoch time
  double model_false_alarm = 0.0, model_miss = 0.0;  ///< the classifier's P (4.36), the study's
  std::uint64_t uncollected = 0;  ///< epochs measured but not collected by the end
};

struct RunMetrics {
  std::uint64_t steps = 0;
  double mission_time = 0.0;  ///< last simulated time seen
  std::uint32_t missed_deadlines = 0;
  double worst_slack = 0.0;
  std::vector<StationaryMetrics> stationary;
  std::vector<AgentMetrics> agents;
  std::uint64_t samples = 0;
  /// Pursuit mission: intruders that entered, were captured, reached the base (MissionEvents).
  std::uint32_t intruders = 0, captured = 0, lost = 0;
  /// Agents that ran dry (AgentState::out_of_fuel; the world records a kOutOfFuel event).
  std::uint32_t out_of_fuel = 0;
  /// Marsupial mission: when the pair's information reached I_f (5.75) and the signal returned by
  /// then, J (5.79), as the world integrated them; reached = false if the run ended first.
  bool pair_reached = false;
  double pair_final_time = 0.0, pair_cost = 0.0;
  /// Sensing mission: one entry per site, in scenario order (empty in other missions).
  std::vector<SensingMetrics> sensing;
  /// Every purchase at a priced depot, in time order, and what they cost together.
  std::vector<Purchase> purchases;
  double fuel_cost = 0.0;
  /// Commands naming a node that does not exist (as destination or on their route): the agent
  /// refuses them.
  std::uint32_t refused_commands = 0;

  bool AllVisited() const;
  /// (captured - lost) / intruders, the seed's capture index (§3.3.7); 0 without intruders.
  double CaptureIndex() const;
  /// The fuel cost per unit time of the periodic regime (3.35): what every agent paid after the
  /// second purchase at the depot of the last purchase (by the agent that made it), up to and
  /// including that last one, over the time between the two. For a periodic schedule that visits
  /// that depot once a period this spans whole periods and leaves the first period (the start,
  /// from the initial fuel) out. 0 with fewer than three such purchases.
  double PeriodicCostRate() const;
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const MissionSpec& spec);
  void Add(const Envelope& e);
  RunMetrics Result() const;

 private:
  const MissionSpec& spec_;
  const SensingConfig* sensing_;  ///< the sensing mission's, or nullptr
  RunMetrics m_;
  std::vector<double> idle_sum_;
  std::vector<std::uint64_t> idle_n_;
  std::map<std::uint32_t, AgentMetrics> agents_;
  std::map<std::uint64_t, std::uint32_t> epoch_node_;  ///< sensing: where the object was
  struct Collected {
    std::uint64_t epoch;
    double time, query_time;
    bool said_present;
  };
  std::map<std::uint32_t, std::vector<Collected>> collected_;  ///< sensing: per site
};

}  // namespace vigil::sim
