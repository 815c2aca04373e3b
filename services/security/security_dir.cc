#include "services/security/security_dir.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace vigil::security {
namespace fs = std::filesystem;
namespace {

std::string Why() { return std::strerror(errno); }

void MakeDir(const std::string& path) {
  if (::mkdir(path.c_str(), kDirMode) != 0)
    throw PkiError(path + ": cannot create the directory: " + Why());
}

/// Writes a new file with its final mode from the start (O_EXCL: never over an existing file).
void WriteFile(const std::string& path, const std::string& text, unsigned mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) throw PkiError(path + ": cannot create the file: " + Why());
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = Why();
      ::close(fd);
      throw PkiError(path + ": cannot write: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw PkiError(path + ": cannot write: " + Why());
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PkiError(path + ": cannot read the file: " + Why());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh empty directory (mode 0700) next to `target`, named after it.
std::string TempSibling(const fs::path& target, const char* tag) {
  std::string pattern =
      (target.parent_path() / ("." + target.filename().string() + tag + "XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw PkiError(target.string() + ": cannot create a temporary directory next to it: " + Why());
  return pattern;
}

/// `dir` without trailing slashes, absolute and normalised.
fs::path Normal(const std::string& dir) {
  std::string d = dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  return fs::absolute(d).lexically_normal();
}

/// Replaces `target` (absent, empty, or any directory when `overwrite`) by the directory `built`.
void SwapIn(const std::string& built, const fs::path& target, bool overwrite) {
  std::error_code ec;
  if (::rename(built.c_str(), target.c_str()) == 0) return;  // absent or empty: done
  if (!overwrite || (errno != ENOTEMPTY && errno != EEXIST))
    throw PkiError(target.string() + ": cannot move the new directory into place: " + Why());
  const std::string old = TempSibling(target, ".old-");
  if (::rename(target.c_str(), old.c_str()) != 0 || ::rename(built.c_str(), target.c_str()) != 0)
    throw PkiError(target.string() + ": cannot replace the directory: " + Why());
  fs::remove_all(old, ec);
}

/// One participant's identity and permissions written into `pdir` (which exists).
struct Issued {
  Credential identity;
  std::string permissions_p7s;
};

Issued WriteParticipant(const std::string& pdir, const Credential& ca, const AccessGrant& grant,
                        const Validity& validity, const DomainRange& domains) {
  Issued out{IssueCertificate(ca, grant.participant, validity), {}};
  const auto info = ReadCertInfo(out.identity.cert_pem);
  const std::string xml =
      PermissionsXml(grant, info.subject_rfc2253, info.not_before, info.not_after, domains);
  out.permissions_p7s = SignSmime(xml, ca);
  WriteFile(pdir + "/cert.pem", out.identity.cert_pem, kPublicMode);
  WriteFile(pdir + "/key.pem", out.identity.key_pem, kKeyMode);
  WriteFile(pdir + "/permissions.xml", xml, kPublicMode);
  WriteFile(pdir + "/permissions.p7s", out.permissions_p7s, kPublicMode);
  return out;
}

/// The self-contained bundle of one participant in `bdir`, whose profile names the files as they
/// will be once `bdir` is at `final_bdir`.
void WriteBundle(const std::string& bdir, const fs::path& final_bdir, const std::string& ca_cert,
                 const std::string& governance_p7s, const std::string& participant,
                 const Issued& issued) {
  const auto files = BundleFiles(final_bdir.string());
  WriteFile(bdir + "/ca_cert.pem", ca_cert, kPublicMode);
  WriteFile(bdir + "/cert.pem", issued.identity.cert_pem, kPublicMode);
  WriteFile(bdir + "/key.pem", issued.identity.key_pem, kKeyMode);
  WriteFile(bdir + "/governance.p7s", governance_p7s, kPublicMode);
  WriteFile(bdir + "/permissions.p7s", issued.permissions_p7s, kPublicMode);
  WriteFile(bdir + "/participant.xml",
            ParticipantProfileXml(files, "vigil_secure_" + DirNameOf(participant)), kPublicMode);
}

void CheckGrants(const SecurityDirOptions& o) {
  std::set<std::string> names;
  for (const auto& g : o.grants) {
    CheckParticipantName(g.participant);
    if (!names.insert(g.participant).second)
      throw PkiError("participant '" + g.participant + "': expected one grant, got two");
  }
  for (const auto& e : o.external) {
    if (!names.count(e))
      throw PkiError("external participant '" + e + "': expected one of the set's participants");
  }
}

}  // namespace

SecurityDirSummary CreateSecurityDir(const SecurityDirOptions& o) {
  CheckGrants(o);
  if (o.dir.empty()) throw PkiError("security directory: expected a path");
  const fs::path target = Normal(o.dir);
  std::error_code ec;
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec))
      throw PkiError(target.string() + ": exists and is not a directory");
    if (!fs::is_empty(target, ec) && !o.overwrite)
      throw PkiError(target.string() +
                     ": exists and is not empty: expected a new or empty directory (or --force "
                     "to replace it)");
  }
  fs::create_directories(target.parent_path(), ec);
  const std::string tmp = TempSibling(target, ".tmp-");
  SecurityDirSummary summary{target.string(), {}, {}};
  try {
    const Credential ca = MakeCa(o.validity);
    MakeDir(tmp + "/ca");
    WriteFile(tmp + "/ca/ca_cert.pem", ca.cert_pem, kPublicMode);
    WriteFile(tmp + "/ca/ca_key.pem", ca.key_pem, kKeyMode);
    const std::string governance = GovernanceXml(o.domains);
    const std::string governance_p7s = SignSmime(governance, ca);
    WriteFile(tmp + "/governance.xml", governance, kPublicMode);
    WriteFile(tmp + "/governance.p7s", governance_p7s, kPublicMode);
    MakeDir(tmp + "/participants");
    if (!o.external.empty()) MakeDir(tmp + "/external");
    for (const auto& g : o.grants) {
      const std::string name = DirNameOf(g.participant);
      MakeDir(tmp + "/participants/" + name);
      const auto issued =
          WriteParticipant(tmp + "/participants/" + name, ca, g, o.validity, o.domains);
      summary.participants.push_back(g.participant);
      for (const auto& e : o.external) {
        if (e != g.participant) continue;
        MakeDir(tmp + "/external/" + name);
        WriteBundle(tmp + "/external/" + name, target / "external" / name, ca.cert_pem,
                    governance_p7s, g.participant, issued);
        summary.bundles.push_back((target / "external" / name).string());
      }
    }
    SwapIn(tmp, target, o.overwrite);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return summary;
}

void IssueIdentity(const std::string& dir, const AccessGrant& grant, const Validity& validity,
                   const DomainRange& domains) {
  CheckParticipantName(grant.participant);
  const fs::path root = Normal(dir);
  const Credential ca{ReadFile((root / "ca/ca_cert.pem").string()),
                      ReadFile((root / "ca/ca_key.pem").string())};
  const std::string name = DirNameOf(grant.participant);
  const fs::path pdir = root / "participants" / name;
  const std::string tmp = TempSibling(pdir, ".tmp-");
  std::error_code ec;
  try {
    const auto issued = WriteParticipant(tmp, ca, grant, validity, domains);
    const fs::path bdir = root / "external" / name;
    if (fs::is_directory(bdir, ec)) {
      const std::string btmp = TempSibling(bdir, ".tmp-");
      try {
        WriteBundle(btmp, bdir, ca.cert_pem, ReadFile((root / "governance.p7s").string()),
                    grant.participant, issued);
      } catch (...) {
        fs::remove_all(btmp, ec);
        throw;
      }
      SwapIn(tmp, pdir, true);
      SwapIn(btmp, bdir, true);
    } else {
      SwapIn(tmp, pdir, true);
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace vigil::security
