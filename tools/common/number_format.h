#pragma once
/// \file
/// How the `vigil` sub-commands print numbers: one function for people, one for files that are
/// read back.

#include <string>

namespace vigil {

/// `v` with `significant` significant digits (printf's %g), for people. A magnitude below 1e-12
/// prints as 0: replays and LP cross-checks leave rounding noise (-3.5e-15 litres) on values that
/// are zero.
std::string Num(double v, int significant = 6);

/// The shorter of %.15g and %.17g that reads back as exactly `v`, for tables that are read back
/// (a merged sweep recomputes its summaries bit for bit).
std::string ExactNum(double v);

}  // namespace vigil
