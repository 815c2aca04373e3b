# Message schemas. Nothing here is hand-written C++: code is generated at build time into the build tree.
#   proto/*.proto -> vigil_proto (scenarios, recordings, results)  [protoc]
#   dds/*.idl     -> vigil_idl   (DDS topic types)                  [fastddsgen, see dds/CMakeLists.txt]
file(GLOB VIGIL_PROTO_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/proto/*.proto")
set(VIGIL_PROTO_OUT "${CMAKE_CURRENT_BINARY_DIR}/proto")
file(MAKE_DIRECTORY "${VIGIL_PROTO_OUT}")
set(VIGIL_PROTO_SOURCES "")
set(VIGIL_PROTO_HEADERS "")
foreach(proto ${VIGIL_PROTO_FILES})
  get_filename_component(stem "${proto}" NAME_WE)
  set(cc "${VIGIL_PROTO_OUT}/${stem}.pb.cc")
  set(h "${VIGIL_PROTO_OUT}/${stem}.pb.h")
  add_custom_command(
    OUTPUT "${cc}" "${h}"
    COMMAND protobuf::protoc --cpp_out=${VIGIL_PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR}/proto ${proto}
    DEPENDS "${proto}" ${VIGIL_PROTO_FILES}
    COMMENT "protoc ${stem}.proto"
    VERBATIM)
  list(APPEND VIGIL_PROTO_SOURCES "${cc}")
  list(APPEND VIGIL_PROTO_HEADERS "${h}")
endforeach()
add_library(vigil_proto STATIC ${VIGIL_PROTO_SOURCES} ${VIGIL_PROTO_HEADERS})
target_include_directories(vigil_proto PUBLIC "${VIGIL_PROTO_OUT}")
target_link_libraries(vigil_proto PUBLIC protobuf::libprotobuf)
set_target_properties(vigil_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# A FileDescriptorSet of every schema, embedded in recordings so they can be read without vigil.
set(VIGIL_DESCRIPTOR_SET "${VIGIL_PROTO_OUT}/vigil_descriptors.pb")
add_custom_command(
  OUTPUT "${VIGIL_DESCRIPTOR_SET}"
  COMMAND protobuf::protoc --include_imports --descriptor_set_out=${VIGIL_DESCRIPTOR_SET}
          -I ${CMAKE_CURRENT_SOURCE_DIR}/proto ${VIGIL_PROTO_FILES}
  DEPENDS ${VIGIL_PROTO_FILES}
  COMMENT "protoc descriptor set"
  VERBATIM)
add_custom_target(vigil_proto_descriptors ALL DEPENDS "${VIGIL_DESCRIPTOR_SET}")
set(VIGIL_DESCRIPTOR_SET "${VIGIL_DESCRIPTOR_SET}" PARENT_SCOPE)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt")
  add_subdirectory(dds)
endif()
