#include "core/visitation/random_problem.h"

#include "core/common/rng.h"

namespace vigil::visitation {

VisitationProblem RandomVisitationProblem(std::uint64_t seed, int n, double lo, double hi) {
  Rng rng = MakeRng(seed, 17);
  VisitationProblem p;
  p.speed = 10.0;
  for (int i = 0; i < n; ++i) {
    VisitObject o;
    o.id = static_cast<std::uint32_t>(i + 1);
    o.position = Point2(100 * Uniform01(rng), 100 * Uniform01(rng));
    p.objects.push_back(o);
  }
  double mean = 0;
  for (const auto& a : p.objects) {
    for (const auto& b : p.objects) mean += (a.position - b.position).norm();
  }
  mean /= n * (n - 1) * p.speed;
  for (auto& o : p.objects) o.deadline = mean * n * (lo + (hi - lo) * Uniform01(rng));
  return p;
}

}  // namespace vigil::visitation
