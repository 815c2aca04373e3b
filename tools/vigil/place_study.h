#pragma once
/// \file
/// `vigil place study`: the Monte Carlo comparison of the placement schemes of §4.6.

#include <string>
#include <vector>

namespace vigil::cmd {

/// Runs `vigil place study ARGS` (called by `vigil place` when its first argument is `study`).
int RunPlaceStudy(const std::vector<std::string>& args);

}  // namespace vigil::cmd
