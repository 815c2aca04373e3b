#pragma once
/// \file
/// How `vigil launch` secures a set: with `--secure DIR` it uses that security directory (vigil
/// security init); with neither option it creates a fresh one for this run under OUT/security
/// (keys readable by the owner only) and uses it; `--insecure` opts out, and the summary and the
/// manifest say so. Every process, the launcher's own participant included, then joins with DDS
/// Security (docs/security.md).

#include <string>

#include "services/dds/dds_transport.h"
#include "sim/mission_spec.h"

namespace vigil::cmd {

struct LaunchSecurity {
  bool enabled = false;
  std::string dir;              ///< the security directory in use (empty when off)
  bool created = false;         ///< made for this run (not --secure)
  std::string external_bundle;  ///< DIR/external/NAME of the --external participant, if any

  /// One line for the summary: "DDS Security on (...)" or "OFF (--insecure): ...".
  std::string Describe() const;
  /// The DDS Security properties of `participant` (checked first: a UsageError names the file
  /// and the reason); empty when off.
  ddsbus::DdsTransport::Properties PropertiesOf(const std::string& participant) const;
};

/// Decides and prepares the security of a launch (see the file comment). `external`: the
/// participant the user runs (--external), which gets a bundle in a created directory.
LaunchSecurity PrepareSecurity(const sim::MissionSpec& spec, const std::string& secure_dir,
                               bool insecure, const std::string& out_dir,
                               const std::string& external);

}  // namespace vigil::cmd
