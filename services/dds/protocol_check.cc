#include "services/dds/protocol_check.h"

#include <algorithm>
#include <vector>

namespace vigil::ddsbus {

namespace {

const char* DurabilityText(int k) {
  switch (k) {
    case PolicyKinds::kVolatile:
      return "volatile";
    case PolicyKinds::kTransientLocal:
      return "transient-local";
    case PolicyKinds::kTransient:
      return "transient";
    default:
      return "persistent";
  }
}

bool HasXcdr1(const std::vector<std::int16_t>& r) {
  return r.empty() || std::find(r.begin(), r.end(), PolicyKinds::kXcdr1) != r.end();
}

}  // namespace

std::string ProtocolMismatch(const Received::RemoteEndpoint& e, const std::string& expected_type,
                             int reader_durability) {
  std::vector<std::string> what;
  if (e.type != expected_type) what.push_back("type '" + e.type + "', not '" + expected_type + "'");
  if (e.writer) {
    if (e.reliability == PolicyKinds::kBestEffort)
      what.push_back("best-effort (the set's readers are reliable)");
    if (e.durability < reader_durability)
      what.push_back(std::string(DurabilityText(e.durability)) + " (a reader here asks " +
                     DurabilityText(reader_durability) + ")");
    if (!e.representation.empty() && e.representation.front() != PolicyKinds::kXcdr1)
      what.push_back("writes XCDR2 (the set uses XCDR1, plain CDR)");
    if (e.partitions != 1)
      what.push_back("in " + std::to_string(e.partitions) +
                     " partitions (a writer publishes in one, its participant's name)");
  } else {
    if (e.durability > PolicyKinds::kTransientLocal)
      what.push_back(std::string("asks ") + DurabilityText(e.durability) +
                     " (the set's writers offer transient-local)");
    if (!HasXcdr1(e.representation)) what.push_back("reads XCDR2 only (the set writes XCDR1)");
  }
  std::string text;
  for (const auto& w : what) text += (text.empty() ? "" : ", ") + w;
  return text;
}

}  // namespace vigil::ddsbus
