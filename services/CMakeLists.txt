# services/: transport. io/ reads and writes files (JSON scenarios via Protobuf's JSON mapping),
# convert/ holds one conversion file per message family (Protobuf/IDL <-> core types).
# vigil_convert is the only library that knows both the schemas and the core types.
file(GLOB VIGIL_CONVERT_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc" "${CMAKE_CURRENT_SOURCE_DIR}/convert/*.cc")
add_library(vigil_convert STATIC ${VIGIL_CONVERT_SOURCES})
find_package(OpenSSL REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(vigil_convert PUBLIC vigil_core vigil_sim vigil_proto
                      PRIVATE OpenSSL::Crypto ZLIB::ZLIB)
vigil_warnings(vigil_convert)

# DDS transport and the process executables live in services/dds and services/bin when present.
foreach(sub os security dds bin)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt")
    add_subdirectory(${sub})
  endif()
endforeach()
