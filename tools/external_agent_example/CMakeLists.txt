# An external mobile agent. Central variant: written only against the IDL-generated types
# (vigil_idl, generated from idl/dds/vigil.idl by fastddsgen) and Fast DDS. Decentralized variant:
# it must decide as its teammates do, so it also links vigil's agent and Coordinator (vigil_sim)
# and vigil's IDL conversion (vigil_dds). See docs/protocol.md.
add_executable(vigil_external_agent external_agent.cc)
target_link_libraries(vigil_external_agent PRIVATE vigil_dds vigil_sim vigil_idl)
target_include_directories(vigil_external_agent PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(vigil_external_agent PROPERTIES CXX_STANDARD 20)
vigil_warnings(vigil_external_agent)
