#pragma once
/// \file
/// Multi-start solver for the marsupial problem (seed §5.2 and the §5.1 variants).
///
/// Like the seed's "number of candidate solutions, fmincon on each, keep the best" (§5.2.4), but
/// on NLopt: every start is a seeded random point of the transcription (transcription.h) and is
/// refined by SLSQP (NLopt LD_SLSQP) with analytic gradients and exact segment integrals. An
/// optional global stage (NLopt GN_ISRES followed by SLSQP) is available for comparison; on the
/// Table 5.1 instances it does not pay (docs/marsupial.md). Every solution is checked against the
/// necessary conditions of §5.2.3 and classified for degeneracy.

#include <cstdint>
#include <vector>

#include "core/common/solve_status.h"
#include "core/common/stop_condition.h"
#include "core/marsupial/marsupial_problem.h"
#include "core/marsupial/necessary_conditions.h"
#include "core/marsupial/transcription.h"

namespace vigil::marsupial {

enum class GlobalStage {
  kNone,   ///< multi-start SLSQP only
  kIsres,  ///< one NLopt GN_ISRES run (budget `global_evaluations`) polished by SLSQP, then the
           ///< starts
};

struct SolverOptions {
  int starts = 32;         ///< seeded SLSQP starts
  int grid = 16;           ///< heading segments per phase
  std::uint64_t seed = 1;  ///< master seed; start i uses MakeRng(seed, i)
  GlobalStage global = GlobalStage::kNone;
  int global_evaluations = 20000;
  int max_evaluations = 3000;  ///< per SLSQP run
  double ftol_rel = 1e-13;     ///< SLSQP relative tolerance on J
  double feasibility = 1e-9;   ///< accepted scaled constraint violation
  double agreement = 1e-6;     ///< relative cost gap under which a start "agrees" with the best
  /// Coarse to fine: the starts run on a coarse grid (the largest divisor of `grid` that is at
  /// most grid / 4, e.g. 4 for 16, 1 for 4 or 6), where SLSQP's dense step is cheap; every coarse
  /// point is exactly a point of the fine grid (each coarse heading repeated), and the `refine`
  /// best feasible ones are polished by SLSQP on the full grid. The plain problem's optimum is
  /// rectilinear (Theorem 5.2.3), which every grid holds exactly. false = every start on `grid`.
  bool coarse_to_fine = true;
  int refine = 2;  ///< coarse points polished on the full grid (coarse_to_fine)

  /// Field paths as in marsupial.proto (`solver.starts`, ...).
  Validation Validate() const;
};

/// What one start ended with (with coarse_to_fine: its coarse point on the full grid, or the
/// polished point if it was refined).
struct StartOutcome {
  double cost = 0.0;       ///< J (unscaled), +inf if it failed
  double violation = 0.0;  ///< max scaled constraint violation
  bool feasible = false;
  int evaluations = 0;
  int nlopt_code = 0;    ///< nlopt_result
  bool refined = false;  ///< polished on the full grid after the coarse stage
};

struct MarsupialResult : SolveSummary {
  std::vector<double> x;  ///< best program point
  Trajectory trajectory;  ///< decoded best point
  bool released = false;  ///< the passenger is deployed (beta - alpha > 0)
  bool released_at_once = false;
  double cost = 0.0;  ///< J (5.79)
  double violation = 0.0;
  std::vector<StartOutcome> starts;
  int feasible_starts = 0;
  int agreeing_starts = 0;         ///< feasible starts within `agreement` of the best cost
  double global_stage_cost = 0.0;  ///< cost reached by the global stage (if run), +inf otherwise
  NecessaryConditions conditions;
  Degeneracy degeneracy = Degeneracy::kNone;
  std::string degeneracy_note;
};

/// Solves `problem` (the solver shape of core/common/solve_status.h): kFeasible with the best
/// feasible start (a local optimum: no bound is proven, stats.proven_bound stays NaN), kFailed when
/// no start is feasible, kStopped (best so far) when `stop` fires, kInvalid. `progress` is called
/// after every start with {starts done, options.starts}.
MarsupialResult Solve(const MarsupialProblem& problem, const SolverOptions& options,
                      const StopCondition& stop = {}, const ProgressFn& progress = {});

/// The coarse grid of SolverOptions::coarse_to_fine for `grid` (= grid when there is none).
int CoarseGrid(int grid);

/// The point of the `fine` transcription with the same trajectory as `x` of the `coarse` one
/// (fine.grid() a multiple of coarse.grid(): each coarse heading repeated).
std::vector<double> Refine(const Transcription& coarse, const Transcription& fine,
                           const std::vector<double>& x);

/// A random program point for start `start` (exposed for tests of the gradients).
std::vector<double> RandomStart(const Transcription& tr, std::uint64_t seed, std::uint64_t start);

}  // namespace vigil::marsupial
