#pragma once
/// \file
/// Direct transcription of the marsupial problem (seed §5.2, variants of §5.1) into a smooth
/// nonlinear program for NLopt.
///
/// Variables (all dimensionless): the phase durations divided by the time scale tau = r0 / max
/// speed -- alpha (carrier alone, passenger on board), T2 = beta - alpha (passenger deployed; beta
/// = t_f without recovery) and, with recovery, T3 = t_f - beta -- and piecewise-constant headings
/// u_c, u_p on `grid` equal segments per phase (controls of 5.70-5.71). alpha = 0 is an
/// immediate release, T2 = 0 a passenger that is never released; both are ordinary bounds, so the
/// release decision is part of the continuous search. Every segment is straight, so the
/// information (5.74) and the cost (5.79) are sums of exact segment integrals of 1/r
/// (segment_integral.h), with analytic gradients by a backward (adjoint) sweep along each path.

#include <vector>

#include "core/marsupial/marsupial_problem.h"
#include "core/marsupial/segment_integral.h"

namespace vigil::marsupial {

/// One agent's piecewise-straight path.
struct Chain {
  double speed = 1.0;
  std::vector<double> headings, durations;  ///< per segment
  std::vector<Point2> nodes;                ///< segment end points, nodes[0] = start
  std::vector<double> times;                ///< time at each node
  std::vector<SegmentIntegral> integrals;   ///< exact integral of 1/r per segment
  double Integral() const;                  ///< sum of integrals (may be +infinity)
};

/// A decoded point of the program: both paths and what they gather and cost.
struct Trajectory {
  double alpha = 0.0, beta = 0.0, final_time = 0.0;
  Chain carrier;             ///< whole mission, phases one after another
  Chain passenger;           ///< from alpha to beta (empty-duration segments if never released)
  double information = 0.0;  ///< I(t_f), (5.74)
  double cost = 0.0;         ///< J, (5.79)
  Point2 ReleasePoint() const;
};

class Transcription {
 public:
  Transcription(const MarsupialProblem& problem, int grid);

  int grid() const { return grid_; }
  int phases() const { return phases_; }
  int size() const { return phases_ * (grid_ + 1) + grid_; }
  double time_scale() const { return tau_; }
  double length_scale() const { return length_; }
  double cost_scale() const { return cost_scale_; }

  /// Variable indices.
  int DurationIndex(int phase) const { return phase; }
  int CarrierHeadingIndex(int segment) const { return phases_ + segment; }
  int PassengerHeadingIndex(int segment) const { return phases_ * (grid_ + 1) + segment; }
  /// Carrier node index of the release point (end of phase 1) and of recovery (end of phase 2).
  int ReleaseNode() const { return grid_; }
  int RecoveryNode() const { return 2 * grid_; }

  std::vector<double> LowerBounds() const;
  std::vector<double> UpperBounds() const;

  Trajectory Decode(const std::vector<double>& x) const;

  /// J / cost_scale and its gradient (if `grad` is not null).
  double Objective(const std::vector<double>& x, double* grad) const;

  /// Equality constraints c(x) = 0, scaled to be O(1): information (5.75) first, then the
  /// variant's (final time, final positions, release locus, recovery 5.43).
  int NumConstraints() const { return num_constraints_; }
  /// `grad` (if not null) is NumConstraints() x size(), row-major.
  void Constraints(const std::vector<double>& x, double* result, double* grad) const;

  /// Gradients of the two path integrals E_c = int 1/r_c dt, E_p = int 1/r_p dt over x.
  void IntegralGradients(const Trajectory& t, std::vector<double>* g_carrier,
                         std::vector<double>* g_passenger) const;

 private:
  /// Gradient over x of F = wc E_c + wp E_p + sum adj_c[i].carrier_node_i + sum
  /// adj_p[i].passenger_node_i.
  std::vector<double> Accumulate(const Trajectory& t, double wc, std::vector<Point2> adj_c,
                                 double wp, const std::vector<Point2>& adj_p) const;

  MarsupialProblem problem_;
  int grid_, phases_;
  double tau_, length_, cost_scale_;
  int num_constraints_;
};

}  // namespace vigil::marsupial
