#pragma once
/// \file
/// What one participant of a secure set may do: the DDS topics it may publish and subscribe to.
/// services/dds derives the grants of a plan from what each process writes and reads
/// (docs/protocol.md); services/security turns them into signed permissions documents. Plain data:
/// no DDS, no OpenSSL.

#include <string>
#include <vector>

namespace vigil::security {

struct AccessGrant {
  /// Participant name as the plan names it ("world", "agent/2", "sensor/1-3", "launcher",
  /// "observer"). It is the certificate's common name and the one DDS partition its writers may
  /// publish in, so that readers can check every sample's source stamp against it.
  std::string participant;
  std::vector<std::string> publish;    ///< DDS topic names, e.g. "vigil/AgentState"
  std::vector<std::string> subscribe;  ///< DDS topic names
};

}  // namespace vigil::security
