// libFuzzer entry point for tests/fuzz/*_fuzz.cc (VIGIL_LIBFUZZER=ON builds, see
// tests/CMakeLists.txt): libFuzzer generates the inputs, the target's FuzzOne() parses them. The
// seed corpus comes from the command line (the ctest passes the target's SeedCorpusDir()).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_driver.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vigil::fuzz::FuzzOne(data, size);
  return 0;
}
