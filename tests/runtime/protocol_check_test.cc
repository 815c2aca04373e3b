// The check of a foreign endpoint against the protocol (services/dds/protocol_check.h): what a
// failed start-up says of each mistake another vendor's participant can make. The DDS test
// (ForeignParticipant, tests/dds/external_agent_test.cc) covers best-effort and a wrong type name
// over a real domain; the other cases are checked here on plain values.
#include <gtest/gtest.h>

#include "services/dds/protocol_check.h"

namespace vigil {
namespace {

using ddsbus::PolicyKinds;
using Endpoint = ddsbus::Received::RemoteEndpoint;

constexpr int kReliable = 2;
constexpr std::int16_t kXcdr2 = 2;

Endpoint Writer() {
  Endpoint e;
  e.writer = true, e.type = "vigil_idl::AgentState", e.reliability = kReliable;
  e.durability = PolicyKinds::kTransientLocal, e.representation = {PolicyKinds::kXcdr1};
  e.partitions = 1;
  return e;
}

std::string Check(const Endpoint& e, int reader_durability = PolicyKinds::kVolatile) {
  return ddsbus::ProtocolMismatch(e, "vigil_idl::AgentState", reader_durability);
}

TEST(ProtocolCheck, AnEndpointAsTheProtocolRequiresIsNotNamed) {
  EXPECT_EQ(Check(Writer(), PolicyKinds::kTransientLocal), "");
  Endpoint r = Writer();
  r.writer = false, r.durability = PolicyKinds::kVolatile, r.representation = {};
  EXPECT_EQ(Check(r), "");  // a reader that names no representation accepts XCDR1
}

TEST(ProtocolCheck, EachMistakeOfAForeignEndpointIsNamed) {
  Endpoint w = Writer();
  w.durability = PolicyKinds::kVolatile;
  EXPECT_EQ(Check(w, PolicyKinds::kTransientLocal),
            "volatile (a reader here asks transient-local)");
  w = Writer();
  w.representation = {kXcdr2};
  EXPECT_EQ(Check(w), "writes XCDR2 (the set uses XCDR1, plain CDR)");
  w = Writer();
  w.partitions = 2;
  EXPECT_EQ(Check(w), "in 2 partitions (a writer publishes in one, its participant's name)");
  w = Writer();
  w.reliability = PolicyKinds::kBestEffort, w.type = "AgentState";
  EXPECT_EQ(Check(w),
            "type 'AgentState', not 'vigil_idl::AgentState', best-effort (the set's "
            "readers are reliable)");
  Endpoint r = Writer();
  r.writer = false, r.durability = PolicyKinds::kTransient, r.representation = {kXcdr2};
  EXPECT_EQ(Check(r),
            "asks transient (the set's writers offer transient-local), reads XCDR2 only "
            "(the set writes XCDR1)");
}

}  // namespace
}  // namespace vigil
