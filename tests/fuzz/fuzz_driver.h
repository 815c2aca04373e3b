#pragma once
/// \file
/// A deterministic mutation fuzzer for the parsers (libFuzzer's entry point shape, so the same
/// targets can be linked against libFuzzer with clang). Each target defines FuzzOne() and the seed
/// corpus directory; the driver mutates seed inputs with a seeded generator for N iterations.
/// A crash, an uncaught exception other than the documented error types, or a sanitizer report
/// fails the test.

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
