#pragma once
/// \file
/// Seeded random persistent-visitation instances, for property tests and benchmarks: n objects
/// uniform in a 100 x 100 square, speed 10, deadlines uniform in [lo, hi] x n x (mean pairwise
/// travel time) - about a deadline of one tour of the objects, so both feasible and infeasible
/// instances occur (lo = 0.6, hi = 1.6 gives roughly 40 % feasible for n = 3..6).

#include <cstdint>

#include "core/visitation/visitation_problem.h"

namespace vigil::visitation {

VisitationProblem RandomVisitationProblem(std::uint64_t seed, int n, double lo = 0.6,
                                          double hi = 1.6);

}  // namespace vigil::visitation
