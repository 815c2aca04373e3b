# vigil_dds: the DDS bus (Fast DDS) implementing the runtime's transport, the process loops and the
# IDL <-> sim conversions (one file per message family). Fast DDS headers: dds_transport.cc only.
file(GLOB VIGIL_DDS_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(vigil_dds STATIC ${VIGIL_DDS_SOURCES})
target_link_libraries(vigil_dds PUBLIC vigil_convert vigil_sim vigil_idl vigil_os vigil_security)
target_compile_definitions(vigil_dds PRIVATE VIGIL_BUILD_REVISION="${VIGIL_BUILD_REVISION}")
vigil_warnings(vigil_dds)
