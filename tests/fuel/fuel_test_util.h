#pragma once
// Helpers shared by the fuel tests: seeded random instances and schedule comparisons.
#include <algorithm>
#include <vector>

#include "core/common/rng.h"
#include "core/fuel/fuel_problem.h"

namespace vigil::fuel::testutil {

/// A small random instance: n objects and q depots in a 10 x 10 square, deadlines and endurance
/// drawn so that roughly half the instances are feasible. Always passes Validate().
inline FuelProblem RandomInstance(std::uint64_t seed, std::size_t n, std::size_t q) {
  Rng rng = MakeRng(seed, 6);
  FuelProblem p;
  auto point = [&] { return Point2(10.0 * Uniform01(rng), 10.0 * Uniform01(rng)); };
  for (std::size_t i = 0; i < n; ++i) {
    p.objects.push_back(
        {static_cast<std::uint32_t>(i + 1), "", point(), 12.0 + 28.0 * Uniform01(rng)});
  }
  for (std::size_t k = 0; k < q; ++k) {
    p.depots.push_back(
        {static_cast<std::uint32_t>(k + 1), "", point(), 1.0 + 3.0 * Uniform01(rng)});
  }
  p.vehicle.speed = 1.0 + Uniform01(rng);
  p.vehicle.consumption_rate = 0.5 + Uniform01(rng);
  p.vehicle.capacity = p.vehicle.consumption_rate * (8.0 + 22.0 * Uniform01(rng));
  p.vehicle.initial_fuel = p.vehicle.capacity;
  // Keep every depot within reach (Validate() rejects unreachable ones).
  for (auto& d : p.depots) {
    d.position = 0.5 * (d.position + p.objects[0].position);
  }
  return p;
}

/// The search bounds used with RandomInstance: tours and cyclic schedules of at most 8 visits.
inline SearchBounds RandomInstanceBounds() {
  SearchBounds b;
  b.max_tour_visits = 8;
  b.max_cycle_length = 8;
  return b;
}

/// Two objects A(0,0), B(8,0) 8 apart and a depot D(4,3) 5 from each; deadlines 20, tank 12.
inline FuelProblem TwoObjectsOneDepot() {
  FuelProblem p;
  p.objects = {{1, "A", Point2(0, 0), 20.0}, {2, "B", Point2(8, 0), 20.0}};
  p.depots = {{1, "D", Point2(4, 3), 2.0}};
  p.vehicle = {1.0, 12.0, 1.0, 12.0};
  return p;
}

/// `a` equals `b` up to rotation (the same periodic schedule read from another visit).
inline bool SameCycle(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t r = 0; r < a.size(); ++r) {
    bool same = true;
    for (std::size_t k = 0; k < a.size() && same; ++k) same = a[k] == b[(k + r) % b.size()];
    if (same) return true;
  }
  return false;
}

}  // namespace vigil::fuel::testutil
