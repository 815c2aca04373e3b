# tools/: the `vigil` command and its helpers (argument parsing, plots, progress, atomic output files).
file(GLOB VIGIL_TOOLS_COMMON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/*.cc")
add_library(vigil_tools_common STATIC ${VIGIL_TOOLS_COMMON_SOURCES})
target_link_libraries(vigil_tools_common PUBLIC vigil_convert vigil_os nlohmann_json::nlohmann_json)
target_compile_definitions(vigil_tools_common PRIVATE VIGIL_BUILD_REVISION="${VIGIL_BUILD_REVISION}")
vigil_warnings(vigil_tools_common)

# Every tools/vigil/*.cc is compiled into the executable itself (not a static library), so the
# sub-commands' static registrations are always linked in.
file(GLOB VIGIL_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/vigil/*.cc")
add_executable(vigil ${VIGIL_CLI_SOURCES})
target_link_libraries(vigil PRIVATE vigil_tools_common)
target_link_libraries(vigil PRIVATE vigil_security)
if(TARGET vigil_dds)
  target_link_libraries(vigil PRIVATE vigil_dds vigil_view)
endif()
vigil_warnings(vigil)

foreach(sub external_agent_example external_agent_cyclone bench_dds_floor)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt")
    add_subdirectory(${sub})
  endif()
endforeach()
