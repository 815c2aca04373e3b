// Fuzzes the .vrec reader: every input either reads (possibly as a torn prefix) or raises
// InputError.
#include "services/io/input_error.h"
#include "services/io/recording.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/recording"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  try {
    const auto rec =
        io::ParseRecording(std::string(reinterpret_cast<const char*>(data), size), "fuzz-input");
    if (rec.torn && rec.torn_at > size) __builtin_trap();  // the torn offset lies inside the input
  } catch (const io::InputError&) {
  }
}

}  // namespace vigil::fuzz
