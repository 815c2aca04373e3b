#pragma once
/// \file
/// The working memory of the pursuit planners (internal to core/pursuit): buffers a Planner keeps
/// between decisions so that a decision allocates nothing once the buffers have grown to the
/// problem's size. Nothing in it carries over into a result: every decision starts from the
/// request alone (the memo is reset to the decision's interception model).

#include <cstdint>
#include <memory>
#include <vector>

#include "core/pursuit/intruder_paths.h"
#include "core/pursuit/pursuit_problem.h"

namespace vigil::pursuit {

/// One child of a mobileAgentsAction node: the step of actions[action] and the sequence's cost.
struct ActionChild {
  StepOutcome out;
  std::size_t action = 0;
  double cost = 0.0;
};

/// One node of mobileAgentsAction's depth-first search: its team actions, the feasible children
/// (children[0, kept)) and the order they are visited in (increasing cost, then action).
struct ActionFrame {
  std::vector<TeamAction> actions;
  std::vector<ActionChild> children;
  std::vector<std::uint32_t> order;
  std::size_t kept = 0;
  std::size_t next = 0;  ///< position in `order` of the next child to visit
};

/// What a Planner holds between decisions: mobileAgentsAction's frames, localSearch's replay
/// buffers and the capture memo of the decision under way.
class PlannerWorkspace {
 public:
  /// Frame `depth` of the search, created on first use; the frames' addresses are stable.
  ActionFrame& Frame(std::size_t depth) {
    while (frames_.size() <= depth) frames_.push_back(std::make_unique<ActionFrame>());
    return *frames_[depth];
  }

  CaptureMemo memo;  ///< reset to each decision's interception model, and to none after it

  /// localSearch's replay buffers: two step outcomes used in turn and the team action of a step.
  StepOutcome step[2];
  TeamAction action;
  std::vector<TeamAction> actions;

 private:
  std::vector<std::unique_ptr<ActionFrame>> frames_;
};

}  // namespace vigil::pursuit
