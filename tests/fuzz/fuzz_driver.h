#pragma once
/// \file
/// Fuzz targets for the parsers. Each target defines FuzzOne() (libFuzzer's entry point shape:
/// bytes in, nothing out) and the seed corpus directory. Two drivers call it: fuzz_driver.cc
/// (the default build) mutates the seed inputs with a seeded generator for N iterations, a
/// deterministic ctest that also runs in the ASan + UBSan build (deploy/sanitize.sh asan);
/// libfuzzer_main.cc (-DVIGIL_LIBFUZZER=ON, clang) hands FuzzOne to libFuzzer. A crash, a
/// sanitizer report or an uncaught exception other than the documented error types fails.

#include <cstddef>
#include <cstdint>
#include <string>

namespace vigil::fuzz {
/// Parses one input. Must return normally for every input (throwing only documented errors,
/// which the target catches itself).
void FuzzOne(const std::uint8_t* data, std::size_t size);
/// Directory (relative to the source root) holding seed inputs.
const char* SeedCorpusDir();
}  // namespace vigil::fuzz
