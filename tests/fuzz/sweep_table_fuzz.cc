// Fuzzes the sweep table reader (`vigil sweep merge`'s runs.csv): every input either parses or
// raises InputError; what parses writes back to a table that parses to the same text again, and
// sorts without trouble (no NaN reaches the merge's order).
#include <algorithm>

#include "services/io/input_error.h"
#include "services/io/sweep_table.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/sweep_table"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<io::SweepTableRow> rows;
  try {
    rows = io::ParseSweepTable(text, "fuzz-input");
  } catch (const io::InputError&) {
    return;  // expected for malformed input; nothing else may escape
  }
  // A cell may hold a ',' or a newline only if the reader let one through: it must not.
  const std::string once = io::FormatSweepTable(rows);
  const std::string twice = io::FormatSweepTable(io::ParseSweepTable(once, "fuzz-output"));
  if (once != twice) __builtin_trap();
  std::sort(rows.begin(), rows.end(), io::SweepRowLess);
}

}  // namespace vigil::fuzz
