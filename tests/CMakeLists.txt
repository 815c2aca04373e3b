# Tests: every directory tests/<area>/ with *_test.cc files becomes one GoogleTest executable
# `vigil_test_<area>`, each test registered with ctest (label = area). tests/bench/*.cc become the
# Google Benchmark executable `vigil_bench` (not run by ctest: speed is measured, not asserted).
find_package(GTest REQUIRED)
include(GoogleTest)

# The layering (docs/development.md): core/ is plain C++, sim/ knows core only, services/io never
# knows services/convert. The link check runs at configure time, the include checks as ctests
# (label common) through one script, tests/check_includes.cmake.
foreach(lib_and_forbidden
        "vigil_core|fastrtps|fastcdr|fastdds|protobuf|spdlog|vigil_proto|vigil_idl|vigil_io|vigil_convert|vigil_sim"
        "vigil_sim|fastrtps|fastcdr|fastdds|protobuf|spdlog|vigil_proto|vigil_idl|vigil_io|vigil_convert")
  string(REPLACE "|" ";" _parts "${lib_and_forbidden}")
  list(POP_FRONT _parts _lib)
  get_target_property(_libs ${_lib} LINK_LIBRARIES)
  if(NOT _libs)
    get_target_property(_libs ${_lib} INTERFACE_LINK_LIBRARIES)
  endif()
  foreach(lib ${_libs})
    foreach(bad ${_parts})
      if(lib MATCHES "${bad}")
        message(FATAL_ERROR "${_lib} must not link ${lib} (docs/development.md, layering)")
      endif()
    endforeach()
  endforeach()
endforeach()
function(vigil_include_check name dir forbidden what)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DDIR=${VIGIL_SOURCE_ROOT}/${dir} "-DFORBIDDEN=${forbidden}"
                   "-DWHAT=${what}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "common")
endfunction()
vigil_include_check(core_has_no_transport_includes core
  "fastdds|fastrtps|fastcdr|google/protobuf|spdlog|nlohmann|fstream|iostream"
  "core/ must stay pure (no DDS, Protobuf, logging or file I/O)")
# sim/: no services, no DDS, no Protobuf (runtime or generated *.pb.h), no generated IDL types
# (idl/dds/vigil.idl -> vigil.h, vigilPubSubTypes.h), no logging library.
vigil_include_check(sim_has_no_services_includes sim
  "services/|fastdds|fastrtps|fastcdr|google/protobuf|[a-z0-9_]+[.]pb[.]h|vigil[.]h|vigilPubSubTypes[.]h|spdlog"
  "sim/ must not include services/, DDS, Protobuf or generated IDL code")
vigil_include_check(io_does_not_include_convert services/io "services/convert/|services/dds/"
  "services/io is below services/convert: it must not include it (nor services/dds)")

# Style (label style): clang-format over every tracked source, clang-tidy (.clang-tidy at the root)
# over vigil's own translation units as this build compiles them. Both skip (exit 77) only when
# the tool is not installed. VIGIL_TIDY_DIRS: the folders clang-tidy reads; core/ only by default
# (~11 s of CPU per file: core/ alone is ~3 min on 2 cores, all four folders ~9 min).
set(VIGIL_TIDY_DIRS "core" CACHE STRING "Folders the clang_tidy test checks (e.g. core;sim;services;tools)")
add_test(NAME clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${VIGIL_SOURCE_ROOT})
add_test(NAME clang_tidy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_tidy.sh ${VIGIL_SOURCE_ROOT}
                                 ${CMAKE_BINARY_DIR} ${VIGIL_TIDY_DIRS})
set_tests_properties(clang_format clang_tidy PROPERTIES LABELS style SKIP_RETURN_CODE 77)
# clang-tidy runs two processes itself.
set_tests_properties(clang_tidy PROPERTIES PROCESSORS 2 TIMEOUT 1200)

# Helpers shared by the test executables (scenario paths, temp dirs, running `vigil`).
file(GLOB VIGIL_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc")
add_library(vigil_test_support STATIC ${VIGIL_TEST_SUPPORT_SOURCES})
target_link_libraries(vigil_test_support PUBLIC vigil_tools_common GTest::gtest)
# PRIVATE: the tree's absolute paths are compiled into test_support.cc alone (SourcePath,
# BinaryDir, VigilCli), so every other test object is the same in any clone and ccache reuses it.
target_compile_definitions(vigil_test_support PRIVATE
  VIGIL_SOURCE_DIR="${VIGIL_SOURCE_ROOT}"
  VIGIL_BINARY_DIR="${CMAKE_BINARY_DIR}"
  VIGIL_CLI="$<TARGET_FILE:vigil>")
vigil_warnings(vigil_test_support)

file(GLOB _areas LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir ${_areas})
  if(NOT IS_DIRECTORY "${dir}")
    continue()
  endif()
  get_filename_component(area "${dir}" NAME)
  if(area STREQUAL "bench" OR area STREQUAL "support" OR area STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS "${dir}/*_test.cc")
  if(NOT _srcs)
    continue()
  endif()
  set(exe vigil_test_${area})
  add_executable(${exe} ${_srcs})
  target_link_libraries(${exe} PRIVATE vigil_test_support GTest::gtest_main)
  if(TARGET vigil_dds)
    target_link_libraries(${exe} PRIVATE vigil_dds)
  endif()
  target_link_libraries(${exe} PRIVATE vigil_security)
  if(TARGET vigil_view)
    target_link_libraries(${exe} PRIVATE vigil_view)
  endif()
  add_dependencies(${exe} vigil)
  vigil_warnings(${exe})
  if(area STREQUAL "dds")
    # Process sets start 11 processes each: run them one at a time so that two of these sets
    # never fight for the 2 cores during discovery (a set that started next to two others once
    # took > 60 s). A lock, not RUN_SERIAL: the set's processes mostly wait on each other, so the
    # other slot runs a unit test beside it (all but clang_tidy: 293 -> 233 s, one run each).
    # COST: a clean tree has no timing history, and ctest would start these last, one after the
    # other, with the other slot idle; started first, the unit tests fill that slot.
    gtest_discover_tests(${exe} PROPERTIES LABELS ${area} RESOURCE_LOCK vigil_dds_set COST 1000
                                           DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${exe} PROPERTIES LABELS ${area} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The TSan job (deploy/sanitize.sh tsan) runs the tests of the Monte Carlo thread pools only:
# ParallelFor (sim/monte_carlo), the pursuit sweep (`vigil sweep --jobs`) and the placement study
# (`vigil place study --jobs`). One executable of the three files that hold them (test names
# prefixed `tsan.`, label tsan) instead of the 19 files of the three areas: ~1 min less compile.
if(VIGIL_SANITIZE MATCHES "thread")
  add_executable(vigil_test_tsan common/monte_carlo_test.cc pursuit/sweep_cli_test.cc
                                 placement/place_cli_test.cc)
  target_link_libraries(vigil_test_tsan PRIVATE vigil_test_support GTest::gtest_main)
  add_dependencies(vigil_test_tsan vigil)
  vigil_warnings(vigil_test_tsan)
  gtest_discover_tests(vigil_test_tsan TEST_PREFIX tsan. PROPERTIES LABELS tsan DISCOVERY_TIMEOUT 60)
endif()

# The intruder of the security tests: a participant written only against the IDL types and Fast
# DDS that reads every topic and forges samples (tests/dds/intruder.cc).
if(TARGET vigil_test_dds AND TARGET vigil_bench_dds_floor)
  add_dependencies(vigil_test_dds vigil_bench_dds_floor)  # tests/dds/floor_bench_test.cc
endif()
if(TARGET vigil_dds AND TARGET vigil_test_dds)
  add_executable(vigil_test_intruder dds/intruder.cc)
  target_link_libraries(vigil_test_intruder PRIVATE vigil_idl vigil_security
                                                    nlohmann_json::nlohmann_json)
  vigil_warnings(vigil_test_intruder)
  add_dependencies(vigil_test_dds vigil_test_intruder)
  # Tests run it as BinaryDir() + "/tests/vigil_test_intruder".
  set_target_properties(vigil_test_intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                       "${CMAKE_BINARY_DIR}/tests")
endif()

if(VIGIL_BUILD_BENCHMARKS)
  file(GLOB _bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc")
  if(_bench_srcs)
    find_package(benchmark REQUIRED)
    add_executable(vigil_bench ${_bench_srcs})
    target_link_libraries(vigil_bench PRIVATE vigil_tools_common benchmark::benchmark_main)
    vigil_warnings(vigil_bench)
  endif()
endif()

# Fuzz targets (tests/fuzz/*_fuzz.cc). By default each is a plain executable that replays its seed
# corpus and a seeded series of mutations of it (tests/fuzz/fuzz_driver.cc): a deterministic ctest.
# With VIGIL_LIBFUZZER=ON (clang) each is a libFuzzer binary (tests/fuzz/libfuzzer_main.cc) under
# ASan + UBSan; its ctest fuzzes for 20000 runs from the seed corpus, keeping what it finds in the
# build tree (fuzz-corpus/<target>), never in the source tree. Run one longer by hand, e.g.
#   build-fuzz/tests/scenario_fuzz -max_total_time=60 build-fuzz/fuzz-corpus/scenario_fuzz tests/fuzz/corpus/scenario
file(GLOB _fuzz_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*_fuzz.cc")
foreach(src ${_fuzz_srcs})
  get_filename_component(name "${src}" NAME_WE)
  if(VIGIL_LIBFUZZER)
    # The seed corpus is the one the target names in SeedCorpusDir().
    file(STRINGS "${src}" _dir_line REGEX "SeedCorpusDir\\(\\) *{ *return *\"[^\"]+\"")
    string(REGEX MATCH "\"([^\"]+)\"" _ "${_dir_line}")
    if(NOT CMAKE_MATCH_1)
      message(FATAL_ERROR "${src}: no SeedCorpusDir() { return \"...\"; } to take the seed corpus from")
    endif()
    set(seeds "${VIGIL_SOURCE_ROOT}/${CMAKE_MATCH_1}")
    set(work "${CMAKE_BINARY_DIR}/fuzz-corpus/${name}")
    file(MAKE_DIRECTORY "${work}")
    add_executable(${name} ${src} "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/libfuzzer_main.cc")
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME ${name} COMMAND ${name} -runs=20000 -seed=1 "${work}" "${seeds}"
             WORKING_DIRECTORY "${VIGIL_SOURCE_ROOT}")
  else()
    add_executable(${name} ${src} "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_driver.cc")
    add_test(NAME ${name} COMMAND ${name} --iterations 20000 --seed 1
             WORKING_DIRECTORY "${VIGIL_SOURCE_ROOT}")
  endif()
  target_link_libraries(${name} PRIVATE vigil_tools_common)
  vigil_warnings(${name})
  set_tests_properties(${name} PROPERTIES LABELS fuzz)
endforeach()

# The Cyclone DDS external agent (tools/external_agent_cyclone, built only when Cyclone is
# installed) for tests/dds/cyclone_agent_test.cc; without it that test is skipped.
if(TARGET vigil_cyclone_agent AND TARGET vigil_test_dds)
  add_dependencies(vigil_test_dds vigil_cyclone_agent)
  # Tests run it as BinaryDir() + "/tools/external_agent_cyclone/vigil_cyclone_agent" (its
  # folder's default output); the define carries no path, so the objects match across clones.
  target_compile_definitions(vigil_test_dds PRIVATE VIGIL_CYCLONE_AGENT=1)
endif()
