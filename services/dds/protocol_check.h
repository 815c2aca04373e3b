#pragma once
/// \file
/// The check of a remote endpoint against what vigil's protocol requires (docs/protocol.md,
/// "Other DDS implementations"): a failed start-up names a foreign participant's endpoint that
/// differs instead of only saying who is missing. Plain values, no Fast DDS header: the policy
/// kinds below are the DDS ones, and dds_transport.cc checks at compile time that Fast DDS's
/// enumerations have these values.

#include <cstdint>
#include <string>

#include "services/dds/dds_transport.h"

namespace vigil::ddsbus {

/// DDS policy kinds and data representation ids as Fast DDS 2.9 numbers them.
struct PolicyKinds {
  static constexpr int kBestEffort = 1;  ///< BEST_EFFORT_RELIABILITY_QOS
  static constexpr int kVolatile = 0, kTransientLocal = 1, kTransient = 2;  ///< durability
  static constexpr std::int16_t kXcdr1 = 0;  ///< XCDR_DATA_REPRESENTATION (plain CDR)
};

/// How remote endpoint `e` differs from the protocol, "" if in nothing checked here: the type
/// name (`expected_type`, our registered name of its topic); for a writer, reliability,
/// durability (at least `reader_durability`, what our reader of its topic asks), data
/// representation and its one partition; for a reader, durability (at most transient-local) and
/// data representation.
std::string ProtocolMismatch(const Received::RemoteEndpoint& e, const std::string& expected_type,
                             int reader_durability);

}  // namespace vigil::ddsbus
