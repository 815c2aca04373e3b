#pragma once
/// \file
/// The whole `main` of every vigil process executable: parses the flags of its role and runs the
/// world or member loop (services/dds/dds_process.h).

#include "sim/process_plan.h"

namespace vigil::ddsbus {

int ProcessMain(int argc, char** argv, sim::Role role);

}  // namespace vigil::ddsbus
