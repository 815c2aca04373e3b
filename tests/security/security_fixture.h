#pragma once
/// \file
/// Shared by the tests/security tests: the access grants of sim/scenarios/visitation-team.json, a
/// security directory made from them once per test executable (EC keys are cheap, but 13
/// identities are still worth making once), and copies of it that a test may break.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "services/convert/runtime_convert.h"
#include "services/dds/endpoints.h"
#include "services/security/security_dir.h"
#include "tests/support/test_support.h"

namespace vigil::test {

inline const std::string& TeamScenario() {
  static const std::string path = SourcePath("sim/scenarios/visitation-team.json");
  return path;
}

/// The grants of visitation-team (11 plan participants, then the launcher and the observer).
inline const std::vector<security::AccessGrant>& TeamGrants() {
  static const auto grants = ddsbus::AccessGrants(convert::LoadMissionSpec(TeamScenario()));
  return grants;
}

inline const security::AccessGrant& GrantOf(const std::string& participant) {
  for (const auto& g : TeamGrants())
    if (g.participant == participant) return g;
  throw std::runtime_error("no grant for " + participant);
}

/// A new security directory of TeamGrants() under a scratch directory that lives as long as the
/// test executable.
inline std::string MakeTeamDir(const std::string& tag, std::vector<std::string> external) {
  static std::vector<std::unique_ptr<ScratchDir>> roots;
  roots.push_back(std::make_unique<ScratchDir>(tag));
  security::SecurityDirOptions o;
  o.dir = roots.back()->File("set");
  o.grants = TeamGrants();
  o.external = std::move(external);
  return security::CreateSecurityDir(o).dir;
}

/// The team's security directory with an external bundle for agent/2, made once.
inline const std::string& TeamSecurityDir() {
  static const std::string dir = MakeTeamDir("security-suite", {"agent/2"});
  return dir;
}

/// A second, unrelated security directory (another CA) of the same grants, made once.
inline const std::string& OtherCaDir() {
  static const std::string dir = MakeTeamDir("security-other", {});
  return dir;
}

/// A copy of `dir` inside `scratch`, to break.
inline std::string CopyOf(const std::string& dir, const ScratchDir& scratch) {
  const std::string to = scratch.File("copy");
  std::filesystem::copy(dir, to, std::filesystem::copy_options::recursive);
  return to;
}

}  // namespace vigil::test
