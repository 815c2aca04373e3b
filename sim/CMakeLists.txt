# vigil_sim: transport-agnostic components (world, sensor, agent, planner, logger sink), the lock-step
# stepper, the in-process bus and the Monte Carlo runner. Depends on vigil_core only.
file(GLOB_RECURSE VIGIL_SIM_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
if(VIGIL_SIM_SOURCES)
  add_library(vigil_sim STATIC ${VIGIL_SIM_SOURCES})
else()
  add_library(vigil_sim INTERFACE)
endif()
if(VIGIL_SIM_SOURCES)
  target_link_libraries(vigil_sim PUBLIC vigil_core)
  vigil_warnings(vigil_sim)
else()
  target_link_libraries(vigil_sim INTERFACE vigil_core)
endif()
