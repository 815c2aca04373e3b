#pragma once
/// \file
/// A deterministic mutation fuzzer for the parsers. Each target defines FuzzOne() (libFuzzer's
/// entry point shape: bytes in, nothing out) and the seed corpus directory; the driver mutates
/// seed inputs with a seeded generator for N iterations. A crash or an uncaught exception other
/// than the documented error types fails the test. No libFuzzer build and no sanitizer exist yet:
/// the targets run in the ordinary build only.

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
