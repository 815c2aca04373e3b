// Fuzzes the strict JSON scenario reader: every input either parses or raises InputError.
#include "scenario.pb.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/scenario"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  pb::Scenario scenario;
  try {
    io::ParseJsonMessage(json, "fuzz-input", &scenario);
  } catch (const io::InputError&) {
    // Expected for malformed input: the error names the input, and nothing else may escape.
  }
}

}  // namespace vigil::fuzz
