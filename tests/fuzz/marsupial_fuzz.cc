// Fuzzes the marsupial scenario reader and its conversion: every input either converts to a valid
// problem or raises InputError naming the field.
#include <algorithm>

#include "marsupial.pb.h"
#include "services/convert/marsupial_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/marsupial"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  pb::MarsupialScenario msg;
  try {
    io::ParseJsonMessage(json, "fuzz-input", &msg);
    const convert::MarsupialInput in = convert::FromProto(msg, "fuzz-input");
    // A converted problem is valid by construction: building its transcription must be safe.
    const marsupial::Transcription tr(in.problem, std::min(in.options.grid, 8));
    (void)tr.Decode(marsupial::RandomStart(tr, 1, 0));
  } catch (const io::InputError&) {
    // Expected for malformed or invalid input.
  }
}

}  // namespace vigil::fuzz
