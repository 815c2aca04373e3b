// services/security/security_check: every way a participant's files can be wrong is found, and
// the message names the file and what was expected.
#include "services/security/security_check.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>

#include "tests/security/security_fixture.h"

namespace vigil::security {
namespace {

namespace fs = std::filesystem;

/// A copy of the suite's directory to break, and the check of one participant in it.
class Broken {
 public:
  explicit Broken(const std::string& participant = "agent/2")
      : scratch_("security-check"),
        dir_(test::CopyOf(test::TeamSecurityDir(), scratch_)),
        name_(participant),
        files_(FilesFor(dir_, participant)) {}
  const ParticipantFiles& files() const { return files_; }
  const std::string& dir() const { return dir_; }
  Credential Ca() const {
    return {test::ReadTextFile(dir_ + "/ca/ca_cert.pem"),
            test::ReadTextFile(dir_ + "/ca/ca_key.pem")};
  }
  void Put(const std::string& path, const std::string& text) const {
    fs::remove(path);
    test::WriteTextFile(path, text);
  }
  /// Expects the check to fail on `file` with a reason containing every one of `words`.
  void Expect(const std::string& file, std::initializer_list<const char*> words) const {
    const auto problem = CheckParticipant(files_, name_);
    ASSERT_TRUE(problem) << "no problem found; expected one in " << file;
    EXPECT_EQ(problem->file, file) << problem->Message();
    for (const char* w : words)
      EXPECT_NE(problem->reason.find(w), std::string::npos)
          << "'" << w << "' not in: " << problem->Message();
    EXPECT_EQ(problem->Message().rfind(file + ": ", 0), 0u);
  }

 private:
  test::ScratchDir scratch_;
  std::string dir_, name_;
  ParticipantFiles files_;
};

std::string OneByteChanged(std::string text, const std::string& near) {
  const auto at = text.find(near);
  EXPECT_NE(at, std::string::npos) << near;
  text[at] = text[at] == 'x' ? 'y' : 'x';
  return text;
}

TEST(SecurityCheck, AnIntactParticipantPasses) {
  const Broken b;
  EXPECT_FALSE(CheckParticipant(b.files(), "agent/2"));
}

TEST(SecurityCheck, MissingFilesAreNamed) {
  const Broken b;
  for (const auto* path : {&b.files().identity_ca, &b.files().cert, &b.files().key,
                           &b.files().governance, &b.files().permissions}) {
    const std::string keep = test::ReadTextFile(*path);
    fs::remove(*path);
    b.Expect(*path, {"missing or unreadable", "expected the"});
    test::WriteTextFile(*path, keep);
  }
  EXPECT_FALSE(CheckParticipant(b.files(), "agent/2"));
}

TEST(SecurityCheck, UnparsableFilesAreNamed) {
  {
    const Broken b;
    b.Put(b.files().cert, "not a certificate\n");
    b.Expect(b.files().cert, {"expected a PEM certificate"});
  }
  {
    const Broken b;
    b.Put(b.files().identity_ca, "-----BEGIN CERTIFICATE-----\nAAAA\n-----END CERTIFICATE-----\n");
    b.Expect(b.files().identity_ca, {"expected a PEM CA certificate"});
  }
  {
    const Broken b;
    b.Put(b.files().key, "-----BEGIN PRIVATE KEY-----\nAAAA\n-----END PRIVATE KEY-----\n");
    b.Expect(b.files().key, {"expected a PEM private key"});
  }
  {
    const Broken b;
    b.Put(b.files().permissions, "<dds/>\n");
    b.Expect(b.files().permissions, {"expected an S/MIME signed document"});
  }
  {
    const Broken b;
    b.Put(b.files().governance, test::ReadTextFile(b.dir() + "/governance.xml"));
    b.Expect(b.files().governance, {"expected an S/MIME signed document"});
  }
}

TEST(SecurityCheck, ExpiredOrNotYetValidCertificate) {
  {
    const Broken b;
    const auto c = IssueCertificate(b.Ca(), "agent/2", {-7200, -3600});
    b.Put(b.files().cert, c.cert_pem);
    b.Put(b.files().key, c.key_pem);
    b.Expect(b.files().cert, {"certificate expired", "valid from", "UTC, now"});
  }
  {
    const Broken b;
    const auto c = IssueCertificate(b.Ca(), "agent/2", {3600, 7200});
    b.Put(b.files().cert, c.cert_pem);
    b.Put(b.files().key, c.key_pem);
    b.Expect(b.files().cert, {"not yet valid"});
  }
  const Broken b;  // the same files a year and a day later
  const auto info = ReadCertInfo(test::ReadTextFile(b.files().cert));
  const auto later = CheckParticipant(b.files(), "agent/2", info.not_after + 86400);
  ASSERT_TRUE(later);
  EXPECT_NE(later->reason.find("expired"), std::string::npos) << later->Message();
}

TEST(SecurityCheck, CertificateOfAnotherCa) {
  const Broken b;
  const std::string other = test::OtherCaDir() + "/participants/agent_2/";
  b.Put(b.files().cert, test::ReadTextFile(other + "cert.pem"));
  b.Put(b.files().key, test::ReadTextFile(other + "key.pem"));
  b.Expect(b.files().cert, {"not issued by the CA in", b.files().identity_ca.c_str()});
}

TEST(SecurityCheck, CertificateOfAnotherParticipant) {
  const Broken b("agent/2");
  const std::string agent1 = b.dir() + "/participants/agent_1/";
  b.Put(b.files().cert, test::ReadTextFile(agent1 + "cert.pem"));
  b.Put(b.files().key, test::ReadTextFile(agent1 + "key.pem"));
  b.Expect(b.files().cert, {"certificate is for 'agent/1'", "expected CN=agent/2"});
}

TEST(SecurityCheck, KeyThatIsNotTheCertificates) {
  const Broken b;
  b.Put(b.files().key, test::ReadTextFile(b.dir() + "/participants/agent_1/key.pem"));
  b.Expect(b.files().key, {"does not belong to the certificate"});
}

TEST(SecurityCheck, TamperedGovernance) {
  const Broken b;
  b.Put(b.files().governance,
        OneByteChanged(test::ReadTextFile(b.files().governance), "ENCRYPT</rtps_protection_kind>"));
  b.Expect(b.files().governance, {"governance signature does not verify", "expected signed by"});
}

TEST(SecurityCheck, GovernanceSignedByAnotherCa) {
  const Broken b;
  b.Put(b.files().governance, test::ReadTextFile(test::OtherCaDir() + "/governance.p7s"));
  b.Expect(b.files().governance, {"does not verify with the CA", "another CA"});
}

TEST(SecurityCheck, TamperedPermissions) {
  const Broken b;
  b.Put(b.files().permissions,
        OneByteChanged(test::ReadTextFile(b.files().permissions), "vigil/AgentState</topic>"));
  b.Expect(b.files().permissions, {"permissions signature does not verify"});
}

TEST(SecurityCheck, PermissionsSignedByAnotherCa) {
  const Broken b;
  b.Put(b.files().permissions,
        test::ReadTextFile(test::OtherCaDir() + "/participants/agent_2/permissions.p7s"));
  b.Expect(b.files().permissions, {"does not verify with the CA", "another CA"});
}

TEST(SecurityCheck, PermissionsOfAnotherSubject) {
  const Broken b("agent/2");
  b.Put(b.files().permissions,
        test::ReadTextFile(b.dir() + "/participants/agent_1/permissions.p7s"));
  b.Expect(b.files().permissions,
           {"no grant for the certificate's subject", "expected CN=agent/2,OU=agent,O=vigil",
            "got CN=agent/1,OU=agent,O=vigil"});
}

TEST(SecurityCheck, PermissionsWhoseValidityIsOver) {
  const Broken b("agent/2");
  const auto info = ReadCertInfo(test::ReadTextFile(b.files().cert));
  const std::time_t now = std::time(nullptr);
  const std::string xml =
      PermissionsXml(test::GrantOf("agent/2"), info.subject_rfc2253, now - 7200, now - 3600, {});
  b.Put(b.files().permissions, SignSmime(xml, b.Ca()));
  b.Expect(b.files().permissions, {"permissions expired"});
}

TEST(SecurityCheck, DocumentsAreCheckedAgainstThePermissionsCa) {
  const Broken b;
  ParticipantFiles f = b.files();
  f.permissions_ca = test::OtherCaDir() + "/ca/ca_cert.pem";  // identity CA unchanged
  const auto problem = CheckParticipant(f, "agent/2");
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->file, f.governance) << problem->Message();
  EXPECT_NE(problem->reason.find(f.permissions_ca), std::string::npos) << problem->Message();
}

TEST(SecurityCheck, DomainOutsideTheDocuments) {
  test::ScratchDir scratch("security-domains");
  SecurityDirOptions o;
  o.dir = scratch.File("set");
  o.grants = {test::GrantOf("world")};
  o.domains = {10, 20};
  const auto f = FilesFor(CreateSecurityDir(o).dir, "world");
  const std::time_t now = std::time(nullptr);
  EXPECT_FALSE(CheckParticipant(f, "world", now));
  EXPECT_FALSE(CheckParticipant(f, "world", now, 10));
  EXPECT_FALSE(CheckParticipant(f, "world", now, 20));
  const auto problem = CheckParticipant(f, "world", now, 21);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->file, f.governance);
  EXPECT_NE(problem->reason.find("covers domains 10-20: expected domain 21"), std::string::npos)
      << problem->Message();
  // Governance over all domains, permissions over 10-20: the permissions are named.
  test::WriteTextFile(scratch.File("gov.p7s"),
                      SignSmime(GovernanceXml({}), {test::ReadTextFile(f.identity_ca),
                                                    test::ReadTextFile(o.dir + "/ca/ca_key.pem")}));
  ParticipantFiles g = f;
  g.governance = scratch.File("gov.p7s");
  const auto perm = CheckParticipant(g, "world", now, 21);
  ASSERT_TRUE(perm);
  EXPECT_EQ(perm->file, f.permissions) << perm->Message();
}

/// Sets TZ for the life of the object (Fast DDS reads permission times as local time).
class ScopedTz {
 public:
  explicit ScopedTz(const char* tz) {
    if (const char* old = std::getenv("TZ")) old_ = old;
    setenv("TZ", tz, 1);
    tzset();
  }
  ~ScopedTz() {
    if (old_)
      setenv("TZ", old_->c_str(), 1);
    else
      unsetenv("TZ");
    tzset();
  }

 private:
  std::optional<std::string> old_;
};

TEST(SecurityCheck, FreshPermissionsInAZoneWestOfUtcAreNotYetValidForFastDds) {
  const Broken b;
  {
    const ScopedTz tz("EST5");  // UTC-5, no daylight saving
    b.Expect(b.files().permissions, {"not yet valid", "as Fast DDS will read them", "TZ=UTC"});
  }
  {
    const ScopedTz tz("UTC");
    EXPECT_FALSE(CheckParticipant(b.files(), "agent/2"));
  }
  const ScopedTz tz("JST-9");  // east of UTC: valid now, the window just ends 9 hours early
  EXPECT_FALSE(CheckParticipant(b.files(), "agent/2"));
}

}  // namespace
}  // namespace vigil::security
