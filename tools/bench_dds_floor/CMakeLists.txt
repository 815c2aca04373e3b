# vigil_bench_dds_floor: the lock-step floor of Fast DDS alone (Clock and StepDone between processes,
# with the set's profile and IDL types): what a set's steps/s cannot exceed. docs/runtime.md,
# "Cost and scale".
add_executable(vigil_bench_dds_floor bench_dds_floor.cc)
target_link_libraries(vigil_bench_dds_floor PRIVATE vigil_idl)
vigil_warnings(vigil_bench_dds_floor)
