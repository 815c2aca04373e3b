#include "tools/vigil/launch_security.h"

#include <filesystem>

#include "services/dds/endpoints.h"
#include "services/security/participant_files.h"
#include "services/security/pki.h"
#include "services/security/security_check.h"
#include "services/security/security_dir.h"
#include "tools/common/cli.h"

namespace vigil::cmd {

std::string LaunchSecurity::Describe() const {
  if (!enabled)
    return "OFF (--insecure): any process that reaches this domain can read and forge the set's "
           "samples";
  return "DDS Security on: authenticated, access-controlled, encrypted (" +
         std::string(created ? "a fresh PKI for this run in " : "--secure ") + dir + ")";
}

ddsbus::DdsTransport::Properties LaunchSecurity::PropertiesOf(
    const std::string& participant) const {
  if (!enabled) return {};
  const auto files = security::FilesFor(dir, participant);
  if (const auto problem = security::CheckParticipant(files, participant))
    throw cli::UsageError("--secure: " + participant + ": " + problem->Message());
  return security::SecurityProperties(files);
}

LaunchSecurity PrepareSecurity(const sim::MissionSpec& spec, const std::string& secure_dir,
                               bool insecure, const std::string& out_dir,
                               const std::string& external) {
  LaunchSecurity s;
  if (insecure && !secure_dir.empty()) throw cli::UsageError("--secure and --insecure: choose one");
  if (insecure) return s;
  s.enabled = true;
  if (!secure_dir.empty()) {
    if (!std::filesystem::is_directory(secure_dir))
      throw cli::UsageError("--secure " + secure_dir +
                            ": no such directory (create it with vigil security init)");
    s.dir = secure_dir;
    // Every participant of the plan must have its files; each process checks its own at start,
    // this names the first one missing before anything is started.
    for (const auto& g : ddsbus::AccessGrants(spec))
      if (g.participant != external && g.participant != ddsbus::kObserver)
        s.PropertiesOf(g.participant);
    return s;
  }
  s.created = true;
  s.dir = out_dir + "/security";
  security::SecurityDirOptions o;
  o.dir = s.dir;
  o.grants = ddsbus::AccessGrants(spec);
  if (!external.empty()) o.external = {external};
  o.validity = security::ValidForDays(7);
  o.overwrite = true;  // a previous run's PKI in the same --out is replaced, never reused
  try {
    security::CreateSecurityDir(o);
  } catch (const security::PkiError& e) {
    throw cli::UsageError(std::string("cannot create the run's PKI: ") + e.what());
  }
  if (!external.empty()) s.external_bundle = s.dir + "/external/" + security::DirNameOf(external);
  return s;
}

}  // namespace vigil::cmd
