# vigil_view: what `vigil view` shows (mission_view: a run's samples -> map and frames as JSON)
# and the web server of its page (view_server, cpp-httplib from Debian's libcpp-httplib-dev,
# linked as the shared library Debian builds, with its pkg-config flags). No DDS, no Protobuf:
# the live view and the replay feed it samples (tools/vigil/cmd_view.cc). The page is services/view/web/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(vigil_view STATIC mission_view.cc view_server.cc)
target_link_libraries(vigil_view PUBLIC vigil_sim nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::HTTPLIB Threads::Threads)
vigil_warnings(vigil_view)
# The page is static files with no build step; `vigil view` finds them next to the build's
# services/ directory (build/services/view/web).
file(GLOB VIGIL_VIEW_WEB CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/web/*")
foreach(f ${VIGIL_VIEW_WEB})
  get_filename_component(name ${f} NAME)
  configure_file(${f} "${CMAKE_CURRENT_BINARY_DIR}/web/${name}" COPYONLY)
endforeach()
