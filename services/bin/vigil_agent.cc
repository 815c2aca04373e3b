// vigil-agent: one participant of a vigil process set (see services/dds/dds_process.h).
#include "services/dds/process_main.h"

int main(int argc, char** argv) {
  return vigil::ddsbus::ProcessMain(argc, argv, vigil::sim::Role::kAgent);
}
