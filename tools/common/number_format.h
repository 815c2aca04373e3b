#pragma once
/// \file
/// How the `vigil` sub-commands print numbers for people (numbers in tables that are read back:
/// io::ExactNum, services/io/sweep_table.h).

#include <string>

namespace vigil {

/// `v` with `significant` significant digits (printf's %g), for people. A magnitude below 1e-12
/// prints as 0: replays and LP cross-checks leave rounding noise (-3.5e-15 litres) on values that
/// are zero.
std::string Num(double v, int significant = 6);

}  // namespace vigil
