#include "services/convert/sensor_entries.h"

#include <regex>
#include <string>

namespace vigil::convert {

std::vector<SensorEntry> SensorEntries(const pb::Scenario& scenario) {
  std::vector<SensorEntry> out;
  for (int i = 0; i < scenario.stationary_size(); ++i) {
    if (scenario.stationary(i).junction()) continue;
    out.push_back({&scenario.stationary(i), static_cast<std::size_t>(i)});
  }
  return out;
}

FieldError ToFileIndex(FieldError error, const std::vector<SensorEntry>& entries) {
  static const std::regex kIndexed(R"(stationary\[(\d+)\])");
  auto rewrite = [&](const std::string& text) {
    std::string out;
    std::sregex_iterator it(text.begin(), text.end(), kIndexed), end;
    std::size_t last = 0;
    for (; it != end; ++it) {
      const auto k = std::stoul((*it)[1]);
      out += text.substr(last, static_cast<std::size_t>(it->position()) - last);
      out += "stationary[" + std::to_string(k < entries.size() ? entries[k].file_index : k) + "]";
      last = static_cast<std::size_t>(it->position() + it->length());
    }
    return out + text.substr(last);
  };
  error.field = rewrite(error.field);
  error.expected = rewrite(error.expected);
  error.got = rewrite(error.got);
  return error;
}

}  // namespace vigil::convert
