#include "sim/chaos_schedule.h"

#include <algorithm>
#include <set>

#include "core/common/rng.h"
#include "sim/lockstep.h"

namespace vigil::sim {

std::vector<FaultSpec> RandomFaults(const MissionSpec& spec, std::uint64_t seed,
                                    std::uint64_t run) {
  std::vector<std::string> names;
  for (const auto& p : PlanProcesses(spec))
    if (p.role != Role::kWorld) names.push_back(p.name);
  const std::uint64_t steps = spec.Steps();
  const std::uint64_t lo = std::max<std::uint64_t>(1, steps / 10),
                      hi = std::max(lo + 1, steps * 8 / 10);
  auto rng = MakeRng(seed, run);
  auto pick = [&](std::uint64_t n) { return static_cast<std::uint64_t>(Uniform01(rng) * n); };
  for (int attempt = 0; attempt < 100; ++attempt) {
    MissionSpec s = spec;
    s.runtime.faults.clear();
    std::set<std::string> used;  // one fault story per participant
    const int count = 1 + static_cast<int>(pick(3));
    for (int i = 0; i < count; ++i) {
      const std::string who = names[pick(names.size())];
      if (!used.insert(who).second) continue;
      const std::uint64_t step = lo + pick(hi - lo);
      const double u = Uniform01(rng);
      if (u < 0.35 && who != "logger") {
        s.runtime.faults.push_back({step, who, FaultKind::kCrash, 0.0});
      } else if (u < 0.7 && who != "planner") {
        s.runtime.faults.push_back({step, who, FaultKind::kCrash, 0.0});
        s.runtime.faults.push_back(
            {std::min(steps, step + 1 + pick(steps / 5 + 1)), who, FaultKind::kRestart, 0.0});
      } else {
        const double seconds =
            std::min(0.2 + 1.3 * Uniform01(rng), 0.5 * spec.runtime.step_timeout);
        s.runtime.faults.push_back({step, who, FaultKind::kPause, seconds});
      }
    }
    SortFaults(&s.runtime.faults);
    if (!s.runtime.faults.empty() && !ValidateFaults(s)) return s.runtime.faults;
  }
  return {};
}

}  // namespace vigil::sim
