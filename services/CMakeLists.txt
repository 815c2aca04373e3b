# services/: everything between the simulation and the outside world. Two libraries, one way:
#   vigil_io       files: the shared input error, strict JSON via Protobuf's JSON mapping, the
#                  `.vrec` recording format (with the sample <-> record codec) and the sweep table.
#                  Knows core/common, sim's message types and the schemas; never services/convert.
#   vigil_convert  one conversion file per message family (scenario schema -> core/sim types),
#                  on top of vigil_io (its errors and JSON reader).
# ctest `io_does_not_include_convert` keeps the direction.
file(GLOB VIGIL_IO_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc")
add_library(vigil_io STATIC ${VIGIL_IO_SOURCES})
find_package(OpenSSL REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(vigil_io PUBLIC vigil_core vigil_sim vigil_proto
                      PRIVATE OpenSSL::Crypto ZLIB::ZLIB nlohmann_json::nlohmann_json)
vigil_warnings(vigil_io)

file(GLOB VIGIL_CONVERT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/convert/*.cc")
add_library(vigil_convert STATIC ${VIGIL_CONVERT_SOURCES})
target_link_libraries(vigil_convert PUBLIC vigil_io vigil_core vigil_sim vigil_proto)
vigil_warnings(vigil_convert)

# DDS transport and the process executables live in services/dds and services/bin when present.
foreach(sub os security view dds bin)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt")
    add_subdirectory(${sub})
  endif()
endforeach()
