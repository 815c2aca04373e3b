#pragma once
/// \file
/// The necessary conditions of seed §5.2.3 evaluated on a computed solution, and the degeneracy
/// verdict.
///
/// Costates are integrated backwards in closed form from the transversality conditions
/// p(t_f) = 0 (5.87), with the jump p_c(alpha-) = p_c(alpha+) + p_p(alpha+) at release, using
/// the costate equations with the sign that follows from H (5.81): dp/dt = -dH/dx =
/// (p_I w k - s gamma) x / r^3. The printed (5.83)-(5.86) have the opposite sign; both are
/// evaluated so the difference is visible (see docs/seed-notes.md, Chapter 5).

#include <string>
#include <vector>

#include "core/marsupial/marsupial_problem.h"
#include "core/marsupial/transcription.h"

namespace vigil::marsupial {

/// Why a computed path may not be "the" optimum even if the solver converged.
enum class Degeneracy {
  kNone,                  ///< rho_c != rho_p and the optimum is determined by the conditions
  kPathIndependentCost,   ///< rho_c == rho_p: J = rho I_f for every feasible path
  kCarrierPathNotUnique,  ///< no release and rho_c <= rho_p: J = rho_c I_f for any carrier path
};

/// Stable lower-case name used in JSON output.
std::string DegeneracyName(Degeneracy d);

/// Classifies the instance; `released` is whether the computed solution deploys the passenger.
/// The classification follows from J = rho_c I_c + rho_p I_p (see MarsupialProblem).
Degeneracy ClassifyDegeneracy(const MarsupialProblem& problem, bool released, std::string* why);

/// One residual with its verdict; `applicable` false means the seed's condition is not derived for
/// this case (a §5.1 variant, or costates that vanish identically).
struct Check {
  std::string name;       ///< e.g. "hamiltonian"
  std::string equation;   ///< seed equation numbers, e.g. "(5.81), (5.88)"
  double residual = 0.0;  ///< dimensionless
  double tolerance = 0.0;
  bool applicable = true;
  std::string note;
  bool Passed() const { return !applicable || residual <= tolerance; }
};

struct NecessaryConditions {
  double p_info = 0.0;        ///< p_I from (5.90) (carrier only when not released)
  double p_info_nlp = 0.0;    ///< multiplier of the information constraint from the program's KKT
  std::vector<Check> checks;  ///< KKT, p_I, H, headings (5.92-5.95), rectilinear, release, sign
  /// Costates (correct sign) at the carrier's and passenger's path nodes.
  std::vector<Point2> carrier_costate, passenger_costate;
  /// Sign check of (5.83)-(5.86): relative error of the costate against a finite-difference
  /// sensitivity of the cost-to-go, for the sign derived from H and for the printed sign.
  double sign_error_derived = 0.0, sign_error_printed = 0.0;
  bool Passed() const;
};

/// Evaluates the conditions at program point `x` (a local solution of `transcription`).
NecessaryConditions EvaluateNecessaryConditions(const MarsupialProblem& problem,
                                                const Transcription& transcription,
                                                const std::vector<double>& x);

}  // namespace vigil::marsupial
