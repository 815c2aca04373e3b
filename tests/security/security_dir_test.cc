// services/security/security_dir: layout, modes, atomic creation, rotation, properties.
#include "services/security/security_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <set>

#include "services/security/security_check.h"
#include "tests/security/security_fixture.h"

namespace vigil::security {
namespace {

namespace fs = std::filesystem;

unsigned ModeOf(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

std::set<std::string> Entries(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

TEST(SecurityDir, LayoutAndModes) {
  const fs::path dir = test::TeamSecurityDir();
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"ca", "external", "governance.p7s",
                                                 "governance.xml", "participants"}));
  EXPECT_EQ(Entries(dir / "ca"), (std::set<std::string>{"ca_cert.pem", "ca_key.pem"}));
  std::set<std::string> names;
  for (const auto& g : test::TeamGrants()) names.insert(DirNameOf(g.participant));
  EXPECT_EQ(Entries(dir / "participants"), names);
  EXPECT_EQ(Entries(dir / "external"), std::set<std::string>{"agent_2"});
  EXPECT_EQ(Entries(dir / "external/agent_2"),
            (std::set<std::string>{"ca_cert.pem", "cert.pem", "governance.p7s", "key.pem",
                                   "participant.xml", "permissions.p7s"}));
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory())
      EXPECT_EQ(ModeOf(e.path()), 0700u) << e.path();
    else if (name == "key.pem" || name == "ca_key.pem")
      EXPECT_EQ(ModeOf(e.path()), 0600u) << e.path();
    else
      EXPECT_EQ(ModeOf(e.path()) & 0022u, 0u) << e.path();  // nobody else may write
  }
  EXPECT_EQ(ModeOf(dir), 0700u);
  EXPECT_EQ(Entries(dir.parent_path()), std::set<std::string>{"set"});  // no temporary left
  for (const auto& g : test::TeamGrants()) {
    const auto f = FilesFor(dir, g.participant);
    for (const auto* p :
         {&f.identity_ca, &f.cert, &f.key, &f.permissions_ca, &f.governance, &f.permissions})
      EXPECT_TRUE(fs::is_regular_file(*p)) << *p;
    const auto problem = CheckParticipant(f, g.participant);
    EXPECT_FALSE(problem) << problem->Message();
  }
  const auto bundle = CheckParticipant(BundleFiles(dir / "external/agent_2"), "agent/2");
  EXPECT_FALSE(bundle) << bundle->Message();
}

TEST(SecurityDir, WrittenPermissionsAreTheGrantsSignedByTheCa) {
  const std::string dir = test::TeamSecurityDir();
  const std::string ca = test::ReadTextFile(dir + "/ca/ca_cert.pem");
  for (const auto& g : test::TeamGrants()) {
    SCOPED_TRACE(g.participant);
    const auto f = FilesFor(dir, g.participant);
    const auto info = ReadCertInfo(test::ReadTextFile(f.cert));
    const std::string xml = test::ReadTextFile(fs::path(f.permissions).replace_extension(".xml"));
    EXPECT_EQ(xml, PermissionsXml(g, info.subject_rfc2253, info.not_before, info.not_after, {}));
    std::string why;
    const auto content = VerifySmime(test::ReadTextFile(f.permissions), ca, &why);
    ASSERT_TRUE(content) << why;
    std::string plain = *content;
    std::erase(plain, '\r');
    EXPECT_EQ(plain, xml);
  }
  std::string why;
  const auto gov = VerifySmime(test::ReadTextFile(dir + "/governance.p7s"), ca, &why);
  ASSERT_TRUE(gov) << why;
  std::string plain = *gov;
  std::erase(plain, '\r');
  EXPECT_EQ(plain, test::ReadTextFile(dir + "/governance.xml"));
  EXPECT_EQ(plain, GovernanceXml({}));
}

TEST(SecurityDir, PropertiesNameEveryFileAsAbsoluteFileUris) {
  const std::string dir = test::TeamSecurityDir();
  const auto f = FilesFor(dir, "agent/1");
  const auto props = SecurityProperties(f);
  ASSERT_EQ(props.size(), 9u);
  std::set<std::string> names;
  for (const auto& [name, value] : props) {
    names.insert(name);
    if (value.rfind("file://", 0) == 0) {
      EXPECT_EQ(value.substr(7, 1), "/") << value;
      EXPECT_TRUE(fs::is_regular_file(value.substr(7))) << value;
    }
  }
  EXPECT_EQ(names,
            (std::set<std::string>{
                "dds.sec.auth.plugin", "dds.sec.auth.builtin.PKI-DH.identity_ca",
                "dds.sec.auth.builtin.PKI-DH.identity_certificate",
                "dds.sec.auth.builtin.PKI-DH.private_key", "dds.sec.access.plugin",
                "dds.sec.access.builtin.Access-Permissions.permissions_ca",
                "dds.sec.access.builtin.Access-Permissions.governance",
                "dds.sec.access.builtin.Access-Permissions.permissions", "dds.sec.crypto.plugin"}));
  EXPECT_EQ(props[0].second, "builtin.PKI-DH");
  EXPECT_EQ(props[3].second, "file://" + f.key);
  const std::string xml = test::ReadTextFile(dir + "/external/agent_2/participant.xml");
  EXPECT_NE(xml.find("profile_name=\"vigil_secure_agent_2\""), std::string::npos);
  for (const auto& [name, value] : SecurityProperties(BundleFiles(dir + "/external/agent_2"))) {
    EXPECT_NE(xml.find("<name>" + name + "</name>"), std::string::npos) << name;
    EXPECT_NE(xml.find("<value>" + value + "</value>"), std::string::npos) << value;
  }
}

TEST(SecurityDir, RefusesANonEmptyDirectoryAndLeavesItAlone) {
  test::ScratchDir scratch("security-refuse");
  fs::create_directories(scratch.File("set"));
  test::WriteTextFile(scratch.File("set/mine.txt"), "keep");
  SecurityDirOptions o;
  o.dir = scratch.File("set");
  o.grants = {test::GrantOf("world")};
  try {
    CreateSecurityDir(o);
    FAIL() << "a non-empty directory was accepted";
  } catch (const PkiError& e) {
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Entries(scratch.File("set")), std::set<std::string>{"mine.txt"});
  EXPECT_EQ(Entries(scratch.path()), std::set<std::string>{"set"});
  o.overwrite = true;
  CreateSecurityDir(o);
  EXPECT_EQ(Entries(scratch.File("set/participants")), std::set<std::string>{"world"});
  EXPECT_FALSE(fs::exists(scratch.File("set/mine.txt")));
  EXPECT_EQ(Entries(scratch.path()), std::set<std::string>{"set"});
  fs::remove_all(scratch.File("set"));
  fs::create_directories(scratch.File("set"));  // an empty directory is fine without overwrite
  o.overwrite = false;
  EXPECT_NO_THROW(CreateSecurityDir(o));
}

TEST(SecurityDir, BadGrantsWriteNothing) {
  test::ScratchDir scratch("security-bad");
  SecurityDirOptions o;
  o.dir = scratch.File("set");
  const auto expect_refused = [&](const char* what) {
    EXPECT_THROW(CreateSecurityDir(o), PkiError) << what;
    EXPECT_TRUE(fs::is_empty(scratch.path())) << what;
  };
  o.grants = {test::GrantOf("world"), test::GrantOf("world")};
  expect_refused("duplicate");
  o.grants = {test::GrantOf("world"), {"agent/*", {}, {}}};
  expect_refused("pattern in a name");
  o.grants = {test::GrantOf("world")};
  o.external = {"agent/9"};
  expect_refused("unknown external");
  o.external.clear();
  o.dir.clear();
  EXPECT_THROW(CreateSecurityDir(o), PkiError);
}

TEST(SecurityDir, IssueIdentityRotatesOneParticipantWithTheSameCa) {
  test::ScratchDir scratch("security-rotate");
  const std::string dir = test::CopyOf(test::TeamSecurityDir(), scratch);
  const auto f = FilesFor(dir, "agent/2");
  const std::string old_cert = test::ReadTextFile(f.cert), old_key = test::ReadTextFile(f.key);
  const std::string old_bundle_cert = test::ReadTextFile(dir + "/external/agent_2/cert.pem");
  const std::string other = test::ReadTextFile(FilesFor(dir, "agent/1").cert);
  IssueIdentity(dir, test::GrantOf("agent/2"), ValidForDays(7));
  EXPECT_NE(test::ReadTextFile(f.cert), old_cert);
  EXPECT_NE(test::ReadTextFile(f.key), old_key);
  EXPECT_EQ(test::ReadTextFile(FilesFor(dir, "agent/1").cert), other);
  EXPECT_EQ(test::ReadTextFile(dir + "/external/agent_2/cert.pem"), test::ReadTextFile(f.cert));
  EXPECT_NE(old_bundle_cert, test::ReadTextFile(f.cert));
  const auto info = ReadCertInfo(test::ReadTextFile(f.cert));
  EXPECT_EQ(info.not_after - info.not_before, 7 * 86400 + 300);
  EXPECT_EQ(ModeOf(f.key), 0600u);
  EXPECT_EQ(ModeOf(fs::path(f.key).parent_path()), 0700u);
  for (const auto* name : {"agent/2", "agent/1"}) {
    const auto problem = CheckParticipant(FilesFor(dir, name), name);
    EXPECT_FALSE(problem) << problem->Message();
  }
  const auto bundle = CheckParticipant(BundleFiles(dir + "/external/agent_2"), "agent/2");
  EXPECT_FALSE(bundle) << bundle->Message();
  EXPECT_EQ(Entries(fs::path(dir) / "participants").size(), test::TeamGrants().size());
  IssueIdentity(dir, {"observer/late", {}, test::GrantOf("observer").subscribe}, ValidForDays(1));
  EXPECT_FALSE(CheckParticipant(FilesFor(dir, "observer/late"), "observer/late"));
  EXPECT_THROW(IssueIdentity(scratch.File("nowhere"), test::GrantOf("world"), ValidForDays(1)),
               PkiError);
}

}  // namespace
}  // namespace vigil::security
