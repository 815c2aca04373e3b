// Fuzzes the .vrec reader (formats 1 and 2, strict and salvage): every input either reads
// (possibly as a torn prefix, or with damage noted) or raises InputError. What reads is also
// exported to MCAP (`vigil record export --mcap`): a file framed by MCAP's magic, or InputError.
#include "services/io/input_error.h"
#include "services/io/mcap_export.h"
#include "services/io/recording.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/recording"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  for (const auto mode : {io::ReadMode::kStrict, io::ReadMode::kSalvage}) {
    try {
      const auto rec = io::ParseRecording(bytes, "fuzz-input", mode);
      if (rec.torn && rec.torn_at > size) __builtin_trap();  // the torn offset lies in the input
      if (rec.damage && mode == io::ReadMode::kStrict) __builtin_trap();  // strict never returns it
      if (rec.damage && rec.damage->offset > size) __builtin_trap();
      if (mode == io::ReadMode::kSalvage) {
        const std::string mcap = io::RecordingToMcap(rec, "fuzz-input");
        if (mcap.size() < 16 || mcap.compare(0, 8, mcap, mcap.size() - 8, 8) != 0) __builtin_trap();
      }
    } catch (const io::InputError&) {
    }
  }
}

}  // namespace vigil::fuzz
