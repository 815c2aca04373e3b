// `vigil security init|check|issue`: the PKI and signed DDS Security documents of a secure set
// (services/security), made from a scenario's plan and its access grants (services/dds/endpoints).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include "services/convert/runtime_convert.h"
#include "services/dds/endpoints.h"
#include "services/security/security_check.h"
#include "services/security/security_dir.h"
#include "sim/process_plan.h"
#include "tools/common/cli.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

namespace fs = std::filesystem;
namespace sec = security;

constexpr const char* kObserverPrefix = "observer/";

/// Takes every `--external NAME[,NAME...]` (or `--external=...`) out of `args`: the parser keeps
/// one value per option, and this one may be repeated.
std::vector<std::string> TakeExternals(std::vector<std::string>* args) {
  std::vector<std::string> names, rest;
  auto add = [&](const std::string& list) {
    std::stringstream s(list);
    for (std::string n; std::getline(s, n, ',');)
      if (!n.empty()) names.push_back(n);
  };
  for (std::size_t i = 0; i < args->size(); ++i) {
    const std::string& a = (*args)[i];
    if (a == "--external") {
      if (i + 1 >= args->size()) throw cli::UsageError("--external needs a value (participant)");
      add((*args)[++i]);
    } else if (a.rfind("--external=", 0) == 0) {
      add(a.substr(11));
    } else {
      rest.push_back(a);
    }
  }
  *args = std::move(rest);
  return names;
}

/// The grants of the scenario's set, plus one observer grant per `observer/<x>` in `extra`.
std::vector<sec::AccessGrant> GrantsFor(const std::string& scenario,
                                        const std::vector<std::string>& extra) {
  if (scenario.empty()) throw cli::UsageError("--scenario is required");
  const auto spec = convert::LoadMissionSpec(scenario);
  auto grants = ddsbus::AccessGrants(spec);
  std::set<std::string> plan;
  for (const auto& p : sim::PlanProcesses(spec)) plan.insert(p.name);
  sec::AccessGrant observer;
  for (const auto& g : grants)
    if (g.participant == ddsbus::kObserver) observer = g;
  std::set<std::string> seen;
  for (const auto& name : extra) {
    if (!seen.insert(name).second) continue;
    if (plan.count(name)) continue;
    if (name.rfind(kObserverPrefix, 0) == 0 && name.size() > std::string(kObserverPrefix).size()) {
      try {
        sec::CheckParticipantName(name);
      } catch (const sec::PkiError& e) {
        throw cli::UsageError(std::string("--external: ") + e.what());
      }
      grants.push_back({name, observer.publish, observer.subscribe});
      continue;
    }
    std::string all;
    for (const auto& p : plan) all += (all.empty() ? "" : ", ") + p;
    throw cli::UsageError("--external: '" + name + "' is not a participant of " + scenario +
                          ": expected one of " + all + ", or observer/<name>");
  }
  return grants;
}

sec::DomainRange Domains(const std::string& text) {
  try {
    return sec::ParseDomainRange(text, "--domains");
  } catch (const sec::PkiError& e) {
    throw cli::UsageError(e.what());
  }
}

sec::Validity Days(int days) {
  try {
    return sec::ValidForDays(days);
  } catch (const sec::PkiError& e) {
    throw cli::UsageError(std::string("--valid-days: ") + e.what());
  }
}

int Init(const std::string& dir, const std::string& scenario, std::vector<std::string> external,
         int days, const std::string& domains, bool force) {
  sec::SecurityDirOptions o;
  o.dir = dir;
  o.validity = Days(days);
  o.domains = Domains(domains);
  o.overwrite = force;
  o.grants = GrantsFor(scenario, external);
  std::set<std::string> seen;
  for (const auto& e : external)
    if (seen.insert(e).second) o.external.push_back(e);
  const auto s = sec::CreateSecurityDir(o);
  std::cout << "wrote " << s.dir << " (mode 0700, keys 0600): a CA valid " << days
            << " days, governance.p7s for domains " << o.domains.min << "-" << o.domains.max
            << " and " << s.participants.size() << " identities:\n";
  for (const auto& p : s.participants) {
    const auto f = sec::FilesFor(s.dir, p);
    std::cout << "  " << p << ": " << fs::path(f.cert).parent_path().string() << "/\n";
  }
  for (const auto& b : s.bundles)
    std::cout << "external bundle (copy it to the participant's host; participant.xml holds the "
                 "dds.sec.* properties): "
              << b << "/\n";
  return 0;
}

/// DIR is either a security directory or one external bundle.
sec::ParticipantFiles FilesOf(const std::string& dir, const std::string& name) {
  if (!fs::exists(dir + "/participants") && fs::exists(dir + "/participant.xml"))
    return sec::BundleFiles(dir);
  return sec::FilesFor(dir, name);
}

int Check(const std::string& dir, const std::string& name, std::optional<int> domain) {
  if (name.empty()) throw cli::UsageError("check needs DIR and NAME (e.g. agent/2)");
  if (domain && (*domain < 0 || *domain > 232))
    throw cli::UsageError("--domain: expected a DDS domain id 0-232, got " +
                          std::to_string(*domain));
  if (const auto problem =
          sec::CheckParticipant(FilesOf(dir, name), name, std::time(nullptr), domain)) {
    std::cout << name << ": " << problem->Message() << "\n";
    return 2;
  }
  std::cout << "ok\n";
  return 0;
}

/// The domain range of an existing directory's governance.xml (what its documents cover).
sec::DomainRange DomainsOfDir(const std::string& dir) {
  std::ifstream in(dir + "/governance.xml");
  std::stringstream s;
  s << in.rdbuf();
  const std::string x = s.str();
  auto value = [&](const std::string& tag) {
    const auto a = x.find("<" + tag + ">"), b = x.find("</" + tag + ">");
    return a == std::string::npos || b == std::string::npos
               ? std::string()
               : x.substr(a + tag.size() + 2, b - a - tag.size() - 2);
  };
  const std::string min = value("min"), max = value("max");
  if (min.empty() || max.empty())
    throw cli::UsageError(dir +
                          "/governance.xml: expected <min> and <max> (the domain range); or "
                          "give --domains A-B");
  return Domains(min + "-" + max);
}

int Issue(const std::string& dir, const std::string& name, const std::string& scenario, int days,
          const std::string& domains, bool domains_given) {
  if (name.empty()) throw cli::UsageError("issue needs DIR and NAME (e.g. agent/2)");
  if (!fs::exists(dir + "/ca/ca_key.pem"))
    throw cli::UsageError(dir + ": expected a security directory (made by `vigil security init`)");
  const auto grants = GrantsFor(scenario, {name});
  for (const auto& g : grants) {
    if (g.participant != name) continue;
    sec::IssueIdentity(dir, g, Days(days), domains_given ? Domains(domains) : DomainsOfDir(dir));
    std::cout << "issued a new certificate, key and permissions for " << name << " in "
              << fs::path(sec::FilesFor(dir, name).cert).parent_path().string() << "/\n";
    return 0;
  }
  throw cli::UsageError("'" + name + "' has no grant in " + scenario);
}

int Security(const std::vector<std::string>& all_args) {
  auto args = all_args;
  const auto external = TakeExternals(&args);
  cli::ArgParser p("vigil security",
                   "PKI and signed DDS Security documents of a secure set: init DIR --scenario S | "
                   "check DIR NAME | issue DIR NAME --scenario S");
  std::string action, dir, name, scenario, domains = "0-232";
  int days = 365;
  bool force = false;
  p.Positional("ACTION", "init, check or issue (re-issue one participant: rotation)", &action);
  p.Positional("DIR", "security directory", &dir);
  p.Positional("NAME", "participant (check, issue), e.g. agent/2", &name, false);
  p.Option("scenario", "init, issue: the scenario whose plan is the set", &scenario);
  p.Option("valid-days", "init, issue: validity of the certificates and permissions", &days);
  p.Option("domains", "init, issue: DDS domain ids the documents cover, A-B", &domains);
  int domain = 0;
  p.Option("domain", "check: also that the documents cover this DDS domain id", &domain);
  p.Switch("force", "init: replace DIR even when it is not empty", &force);
  // Listed for --help only: TakeExternals has removed every occurrence before Parse.
  std::string external_help;
  p.Option("external",
           "init: a participant run outside vigil launch (plan participant or observer/<name>; "
           "repeatable or comma list): also write DIR/external/<name>/",
           &external_help);
  p.Parse(args);
  try {
    if (action == "init") {
      if (!name.empty()) throw cli::UsageError("init takes DIR only, got also '" + name + "'");
      return Init(dir, scenario, external, days, domains, force);
    }
    if (!external.empty()) throw cli::UsageError("--external: init only");
    if (action == "check")
      return Check(dir, name, p.Given("domain") ? std::optional<int>(domain) : std::nullopt);
    if (action == "issue") return Issue(dir, name, scenario, days, domains, p.Given("domains"));
  } catch (const sec::PkiError& e) {
    std::cerr << "vigil security: error: " << e.what() << "\n";
    return 2;
  }
  throw cli::UsageError("unknown action '" + action + "': expected init, check or issue");
}

}  // namespace
VIGIL_COMMAND("security", "create and check the certificates and signed documents of a secure set",
              &Security);
}  // namespace vigil::cmd
