#pragma once
/// \file
/// The marsupial mission (seed Chapter 5 on the runtime, docs/marsupial.md "On the runtime"): a
/// carrier and its passenger, two processes, fly the paths core/marsupial finds for the scenario's
/// pair (the plain §5.2 problem); the passenger rides on the carrier until the release at alpha
/// and flies its own path from there. The world integrates the information both gather about the
/// object at the origin (5.74) and the signal they return to the opponent's sensor there (5.79)
/// from the positions the agents publish, and ends the pair's mission when the information reaches
/// I_f (5.75): the run's J is then comparable with `vigil marsupial`'s.
///
/// Every process that needs the paths solves the same deterministic problem (same starts, grid and
/// seed); one process solves once (SolvedPair caches by the problem's parameters).

#include <cstdint>
#include <memory>

#include "core/marsupial/marsupial_problem.h"
#include "core/marsupial/marsupial_solver.h"
#include "sim/mission.h"
#include "sim/mission_config.h"

namespace vigil::sim {

/// The mission's configuration (scenario section `marsupial_pair`).
struct MarsupialPairConfig : virtual MissionConfig {
  std::uint32_t carrier = 1, passenger = 2;  ///< mobile agent ids
  marsupial::MarsupialProblem problem;       ///< carrier_start = the base, unless given
  marsupial::SolverOptions options;
  bool start_given =
      false;  ///< marsupial_pair.carrier_start set: the pair need not start at the base
};

/// The solver's answer for `c` (kFeasible, or the reason it has none), solved once per process.
const marsupial::MarsupialResult& SolvedPair(const MarsupialPairConfig& c);

/// Where an agent of the pair is at time t on the solved trajectory: the carrier on its chain,
/// the passenger on the carrier until alpha and on its own chain from there; each stays where its
/// chain ends.
Point2 PairPosition(const marsupial::Trajectory& t, bool passenger, double time);

/// World-side integration of (5.74) and (5.79) with the trapezoid rule over the agents' published
/// positions (docs/marsupial.md states the error bound).
class PairIntegrator {
 public:
  explicit PairIntegrator(const MarsupialPairConfig& c);
  /// Adds the step from `t0` to `t1` with the agents' positions at both ends; the passenger counts
  /// only while deployed (alpha <= t). Returns true when I reaches I_f within the step (then
  /// final_time() and cost() are interpolated to the crossing).
  bool Add(double t0, double t1, const Point2& carrier0, const Point2& carrier1,
           const Point2& passenger0, const Point2& passenger1);
  double information() const { return information_; }
  double cost() const { return cost_; }
  double final_time() const { return final_time_; }
  bool done() const { return done_; }

 private:
  const MarsupialPairConfig& c_;
  double alpha_ = 0.0;
  double information_ = 0.0, cost_ = 0.0, final_time_ = 0.0;
  bool done_ = false;
};

/// The pair's part of a scenario, whichever mission flies it: the ids of two mobile agents that
/// start at the base, the plain problem, a solvable one.
Validation ValidatePair(const MissionSpec& spec);

class MarsupialMission : public Mission {
 public:
  std::string Name() const override { return "marsupial"; }
  /// Nothing to decide online: a coordinator that commands no one.
  std::unique_ptr<Coordinator> MakeCoordinator(const MissionSpec& spec) const override;
  std::unique_ptr<GroundTruth> MakeGroundTruth(const MissionSpec& spec) const override;
  std::unique_ptr<Component> MakeAgent(const MissionSpec& spec, std::uint32_t id) const override;
  /// The pair's ids, the plain problem, one stationary agent (the object) at the origin, the base
  /// at the carrier's start, speeds as in the section, and a solvable problem.
  Validation Validate(const MissionSpec& spec) const override;
};

}  // namespace vigil::sim
