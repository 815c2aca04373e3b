# The process executables: one DDS participant each, thin mains over services/dds.
# `vigil_processes` builds them all (deploy/main.sh: the main job needs these and `vigil` only).
add_custom_target(vigil_processes)
foreach(role world sensor agent planner logger)
  add_executable(vigil-${role} vigil_${role}.cc)
  target_link_libraries(vigil-${role} PRIVATE vigil_dds)
  vigil_warnings(vigil-${role})
  add_dependencies(vigil_processes vigil-${role})
endforeach()
# The Fast DDS profile next to the executables, so `vigil launch` finds it from any directory.
configure_file("${VIGIL_SOURCE_ROOT}/deploy/profiles/vigil.xml" "${CMAKE_CURRENT_BINARY_DIR}/vigil.xml" COPYONLY)
configure_file("${VIGIL_SOURCE_ROOT}/deploy/profiles/vigil-hosts.xml" "${CMAKE_CURRENT_BINARY_DIR}/vigil-hosts.xml" COPYONLY)
