cmake_minimum_required(VERSION 3.25)
project(vigil VERSION 0.1.0 LANGUAGES CXX)

# vigil: heterogeneous autonomous agents monitoring an area (see README.md).
# One CMake target per module; dependencies point down only:
#   vigil_core  <- vigil_sim <- services (vigil_convert, vigil_dds, executables) <- tools (vigil)
#   vigil_proto / vigil_idl are generated from idl/ and are never linked by vigil_core.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths under the source root are hashed relative to it, and the compile folder is left out of
  # the hash, so a second clone of the same tree (CI's, a worktree) reuses the first one's objects
  # instead of compiling everything again. Defines that hold an absolute path (VIGIL_SOURCE_DIR)
  # still differ, and so still miss, as they must.
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}"
                                  CCACHE_NOHASHDIR=true "${CCACHE_PROGRAM}")
endif()

option(VIGIL_BUILD_TESTS "Build the test suite" ON)
option(VIGIL_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(VIGIL_WERROR "Treat warnings as errors on vigil's own targets (switch off for other compilers)" ON)

# Sanitizer builds (deploy/sanitize.sh): every target of the build, generated code included, is
# compiled and linked with -fsanitize=<list>. "address,undefined" also makes UBSan findings fatal.
set(VIGIL_SANITIZE "" CACHE STRING "Sanitizers for the whole build: address,undefined | thread | empty")
if(VIGIL_SANITIZE)
  if(NOT VIGIL_SANITIZE MATCHES "^(address|undefined|thread|leak)(,(address|undefined|thread|leak))*$")
    message(FATAL_ERROR "VIGIL_SANITIZE='${VIGIL_SANITIZE}': expected a list like address,undefined or thread")
  endif()
  add_compile_options(-fsanitize=${VIGIL_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${VIGIL_SANITIZE})
  if(VIGIL_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
# Extra flags for the code the tests spend their time in (vigil_core, vigil_sim, vigil_io) only.
# The sanitizer builds compile everything at -O0 (under ASan half the compile time of -O1) and
# these three libraries at -O1 (VIGIL_HOT_FLAGS="-O1": later on the command line, so it wins).
# vigil_io holds the recording reader and the MCAP export that recording_fuzz runs on every
# input: at -O0 that one fuzz test took ~140 s of the asan job, at -O1 56 s.
set(VIGIL_HOT_FLAGS "" CACHE STRING "Extra compile flags for vigil_core, vigil_sim and vigil_io only, e.g. -O1")

# libFuzzer (clang only): the fuzz targets in tests/fuzz become libFuzzer binaries instead of
# seed-corpus replay tests; everything is instrumented for coverage, ASan and UBSan.
option(VIGIL_LIBFUZZER "Build tests/fuzz as libFuzzer binaries (needs clang and its libFuzzer)" OFF)
if(VIGIL_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VIGIL_LIBFUZZER needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14), "
                        "not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(VIGIL_SANITIZE)
    message(FATAL_ERROR "VIGIL_LIBFUZZER brings its own sanitizers (address,undefined): leave VIGIL_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(Protobuf REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

# Warnings for vigil's own targets (generated code is compiled without them). They are errors
# (VIGIL_WERROR, on by default) so that a new warning fails the build that introduced it instead of
# piling up; a compiler with other warnings than the GCC 12 of Debian 12 can switch it off.
function(vigil_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wnull-dereference -Wno-missing-field-initializers)
  if(VIGIL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(VIGIL_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's -Wmaybe-uninitialized is wrong under sanitizer instrumentation (it flags
    # std::function inside libstdc++'s <regex> at -O1 -fsanitize=address); GCC's manual warns
    # that -fsanitize changes which warnings it gives. The normal build still checks it.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

# Every vigil target includes headers relative to the repository root, e.g. "core/common/stop_condition.h".
set(VIGIL_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")

# Build revision, stamped into recordings and manifests.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
                OUTPUT_VARIABLE VIGIL_BUILD_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT VIGIL_BUILD_REVISION)
  set(VIGIL_BUILD_REVISION "unknown")
endif()

add_subdirectory(core)
add_subdirectory(idl)
add_subdirectory(sim)
add_subdirectory(services)
add_subdirectory(tools)
if(VIGIL_HOT_FLAGS)
  separate_arguments(_hot_flags UNIX_COMMAND "${VIGIL_HOT_FLAGS}")
  foreach(hot vigil_core vigil_sim vigil_io)
    get_target_property(_type ${hot} TYPE)
    if(NOT _type STREQUAL "INTERFACE_LIBRARY")
      target_compile_options(${hot} PRIVATE ${_hot_flags})
    endif()
  endforeach()
endif()
if(VIGIL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
