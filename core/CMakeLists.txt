# vigil_core: the seed's models and algorithms. Plain C++ with Eigen and NLopt only:
# no DDS, no Protobuf, no I/O. tests/CMakeLists.txt fails the configure step if this ever changes.
file(GLOB_RECURSE VIGIL_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(vigil_core STATIC ${VIGIL_CORE_SOURCES})
target_include_directories(vigil_core PUBLIC "${VIGIL_SOURCE_ROOT}")
target_link_libraries(vigil_core PUBLIC Eigen3::Eigen NLopt::nlopt Threads::Threads)
vigil_warnings(vigil_core)
# COIN-OR Clp: the LP solver of the fuel purchase cross-check (core/fuel/fuel_purchase_lp.cc).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
target_link_libraries(vigil_core PUBLIC PkgConfig::CLP)
# The Monte Carlo placement study's loops (the roaming walk, the exhaustive search) run 14 % faster
# at -O3 than at -O2, with identical tables (docs/measurements.md, "Place study row"). -O3 changes
# no floating-point rule (no -ffast-math), so results stay bit for bit the same. In the sanitizer
# builds this comes after VIGIL_HOT_FLAGS and wins there too.
set_source_files_properties(placement/study.cc placement/objective.cc placement/solver.cc
                            PROPERTIES COMPILE_OPTIONS "-O3")
