#pragma once
/// \file
/// The start-up check of a secure participant: before creating its DDS participant, a vigil
/// process checks its security files and refuses to start (exit 2) with a message naming the file
/// and what was expected, instead of the DDS plugins' terse log line and a participant that
/// silently matches nobody.

#include <ctime>
#include <optional>
#include <string>

#include "services/security/participant_files.h"

namespace vigil::security {

/// What is wrong with one participant's security files.
struct Problem {
  std::string file;    ///< the file at fault
  std::string reason;  ///< what is wrong and what was expected
  /// "FILE: REASON".
  std::string Message() const { return file + ": " + reason; }
};

/// Checks, in this order: every file exists and is readable; both CA certificates parse and are
/// valid at `now`; the identity certificate parses, is valid at `now`, was issued by the identity
/// CA and has CN = `participant`; the private key parses and belongs to the certificate; the
/// governance and the permissions are S/MIME documents signed by the permissions CA; the
/// permissions name the certificate's subject and their validity includes `now`, both as written
/// (UTC) and as Fast DDS 2.9.1 reads it (as local time: in a process whose time zone is west of
/// UTC, fresh permissions are not yet valid). The first problem found, or nullopt when the
/// participant can start. With `domain`, also that the governance and the permissions cover that
/// DDS domain id (outside them Fast DDS creates the participant but refuses every reader and
/// writer: "Not found topic access rule for topic ...").
std::optional<Problem> CheckParticipant(const ParticipantFiles& files,
                                        const std::string& participant,
                                        std::time_t now = std::time(nullptr),
                                        std::optional<int> domain = std::nullopt);

}  // namespace vigil::security
