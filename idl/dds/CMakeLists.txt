# vigil_idl: DDS topic types generated from *.idl by fastddsgen at build time (never committed).
# -cs: case-sensitive identifiers (without it `Stamp stamp;` is rejected as a duplicate).
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

file(GLOB VIGIL_IDL_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.idl")
set(VIGIL_IDL_OUT "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${VIGIL_IDL_OUT}")
set(VIGIL_IDL_SOURCES "")
foreach(idl ${VIGIL_IDL_FILES})
  get_filename_component(stem "${idl}" NAME_WE)
  set(outs "${VIGIL_IDL_OUT}/${stem}.h" "${VIGIL_IDL_OUT}/${stem}.cxx"
           "${VIGIL_IDL_OUT}/${stem}PubSubTypes.h" "${VIGIL_IDL_OUT}/${stem}PubSubTypes.cxx")
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${VIGIL_IDL_OUT}"
    COMMAND ${FASTDDSGEN} -replace -cs -d "${VIGIL_IDL_OUT}" "${idl}"
    DEPENDS "${idl}"
    COMMENT "fastddsgen ${stem}.idl"
    VERBATIM)
  list(APPEND VIGIL_IDL_SOURCES ${outs})
endforeach()
add_library(vigil_idl STATIC ${VIGIL_IDL_SOURCES})
target_include_directories(vigil_idl PUBLIC "${VIGIL_IDL_OUT}")
target_link_libraries(vigil_idl PUBLIC fastrtps fastcdr)
set_target_properties(vigil_idl PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_STANDARD 17)
