#include "core/common/solve_status.h"

namespace vigil {

std::string_view SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kFeasible:
      return "feasible";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kFailed:
      return "failed";
    case SolveStatus::kStopped:
      return "stopped";
    case SolveStatus::kInvalid:
      return "invalid";
  }
  return "unknown";
}

}  // namespace vigil
