# An external mobile agent written only against the IDL-generated types (vigil_idl, generated from
# idl/dds/vigil.idl by fastddsgen) and Fast DDS: no vigil library. See docs/protocol.md.
add_executable(vigil_external_agent external_agent.cc)
target_link_libraries(vigil_external_agent PRIVATE vigil_idl)
set_target_properties(vigil_external_agent PROPERTIES CXX_STANDARD 17)
vigil_warnings(vigil_external_agent)
