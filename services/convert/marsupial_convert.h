#pragma once
/// \file
/// Conversion of marsupial scenario files (idl/proto/marsupial.proto) to the core problem and
/// solver options (core/marsupial/). Errors name the file, the field and what was expected.

#include <string>

#include "core/marsupial/marsupial_problem.h"
#include "core/marsupial/marsupial_solver.h"
#include "marsupial.pb.h"

namespace vigil::convert {

struct MarsupialInput {
  marsupial::MarsupialProblem problem;
  marsupial::SolverOptions options;
};

/// Converts and validates (problem and options); throws io::InputError(source, field, expected).
MarsupialInput FromProto(const pb::MarsupialScenario& msg, const std::string& source);

/// Reads `path` strictly (unknown fields, wrong types are errors) and converts it.
MarsupialInput LoadMarsupialScenario(const std::string& path);

}  // namespace vigil::convert
