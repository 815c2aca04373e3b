// services/security/security_documents: governance, permissions per grant, S/MIME signatures.
#include "services/security/security_documents.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/security/security_fixture.h"

namespace vigil::security {
namespace {

const Credential& Ca() {
  static const Credential ca = MakeCa(ValidForDays(30));
  return ca;
}

/// The texts of every <tag> element inside the first <block>...</block> of `xml`, in order;
/// `found` says whether the block is there at all.
std::vector<std::string> Inside(const std::string& xml, const std::string& block,
                                const std::string& tag, bool* found = nullptr) {
  std::vector<std::string> out;
  const auto a = xml.find("<" + block + ">"), b = xml.find("</" + block + ">");
  if (found) *found = a != std::string::npos && b != std::string::npos;
  if (a == std::string::npos || b == std::string::npos) return out;
  const std::string part = xml.substr(a, b - a);
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  for (auto at = part.find(open); at != std::string::npos; at = part.find(open, at + 1)) {
    const auto start = at + open.size();
    out.push_back(part.substr(start, part.find(close, start) - start));
  }
  return out;
}

std::string Strip(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '\r'), s.end());
  return s;
}

// Endpoint discovery is not protected on its own (Fast DDS 2.9.1 left pairs unmatched with it):
// RTPS protection encrypts every message but the participant announcements and handshakes.
TEST(SecurityDocuments, GovernanceProtectsEverythingAndAdmitsOnlyAuthenticatedParticipants) {
  const std::string g = GovernanceXml({0, 232});
  for (const char* must :
       {"<min>0</min>", "<max>232</max>", "<allow_unauthenticated_participants>false<",
        "<enable_join_access_control>true<", "<discovery_protection_kind>NONE<",
        "<liveliness_protection_kind>ENCRYPT<", "<rtps_protection_kind>ENCRYPT<",
        "<topic_expression>*</topic_expression>", "<enable_discovery_protection>false<",
        "<enable_liveliness_protection>true<", "<enable_read_access_control>true<",
        "<enable_write_access_control>true<", "<metadata_protection_kind>ENCRYPT<",
        "<data_protection_kind>ENCRYPT<"})
    EXPECT_NE(g.find(must), std::string::npos) << must;
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = g.find(what); at != std::string::npos; at = g.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<domain_rule>"), 1u);
  EXPECT_EQ(count("<topic_rule>"), 1u);
  EXPECT_NE(GovernanceXml({200, 210}).find("<min>200</min>"), std::string::npos);
}

TEST(SecurityDocuments, EveryGrantListsExactlyItsTopicsWithTheRightPartitions) {
  ASSERT_EQ(test::TeamGrants().size(), 13u);
  for (const auto& g : test::TeamGrants()) {
    SCOPED_TRACE(g.participant);
    const std::string subject = "CN=" + g.participant + ",OU=" + RoleOf(g.participant) + ",O=vigil";
    const std::string x = PermissionsXml(g, subject, 1797415200, 1797415200 + 86400, {0, 232});
    EXPECT_NE(x.find("<grant name=\"" + g.participant + "\">"), std::string::npos);
    EXPECT_EQ(Inside(x, "validity", "not_before"), std::vector<std::string>{"2026-12-16T10:00:00"});
    EXPECT_EQ(Inside(x, "validity", "not_after"), std::vector<std::string>{"2026-12-17T10:00:00"});
    EXPECT_NE(x.find("<subject_name>" + subject + "</subject_name>"), std::string::npos);
    EXPECT_NE(x.find("<default>DENY</default>"), std::string::npos);
    bool has_pub = false, has_sub = false;
    EXPECT_EQ(Inside(x, "publish", "topic", &has_pub), g.publish);
    EXPECT_EQ(Inside(x, "subscribe", "topic", &has_sub), g.subscribe);
    EXPECT_EQ(has_pub, !g.publish.empty());
    EXPECT_EQ(has_sub, !g.subscribe.empty());
    if (has_pub) {
      EXPECT_EQ(Inside(x, "publish", "partition"), std::vector<std::string>{g.participant});
    }
    if (has_sub) {
      EXPECT_EQ(Inside(x, "subscribe", "partition"), std::vector<std::string>{"*"});
    }
  }
  const auto& obs = test::GrantOf("observer");
  EXPECT_TRUE(obs.publish.empty());
  EXPECT_EQ(PermissionsXml(obs, "CN=observer", 0, 1, {}).find("<publish>"), std::string::npos);
}

TEST(SecurityDocuments, TextIsEscaped) {
  AccessGrant g{"agent/1", {"a&b<c>"}, {"q\"'"}};
  const std::string x = PermissionsXml(g, "CN=x&y", 0, 1, {});
  EXPECT_NE(x.find("<topic>a&amp;b&lt;c&gt;</topic>"), std::string::npos);
  EXPECT_NE(x.find("<topic>q&quot;&apos;</topic>"), std::string::npos);
  EXPECT_NE(x.find("<subject_name>CN=x&amp;y</subject_name>"), std::string::npos);
  EXPECT_EQ(XmlEscape("plain/Name-1"), "plain/Name-1");
}

TEST(SecurityDocuments, SignaturesVerifyWithTheCaAndFailAfterAOneByteChange) {
  const std::string text = GovernanceXml({});
  const std::string signed_text = SignSmime(text, Ca());
  EXPECT_NE(signed_text.find("Content-Type: multipart/signed"), std::string::npos);
  EXPECT_NE(signed_text.find("Content-Type: text/plain"), std::string::npos);
  std::string why;
  const auto content = VerifySmime(signed_text, Ca().cert_pem, &why);
  ASSERT_TRUE(content) << why;
  EXPECT_EQ(Strip(*content), text);

  std::string tampered = signed_text;
  const auto at = tampered.find("ENCRYPT</rtps_protection_kind>");
  ASSERT_NE(at, std::string::npos);
  tampered[at] = 'X';
  EXPECT_FALSE(VerifySmime(tampered, Ca().cert_pem, &why));
  EXPECT_NE(why.find("does not verify"), std::string::npos) << why;

  std::string bad_sig = signed_text;  // a byte in the base64 signature block
  const auto sig = bad_sig.find("application/x-pkcs7-signature; name=");
  ASSERT_NE(sig, std::string::npos);
  const auto body = bad_sig.find("\n\n", sig) != std::string::npos ? bad_sig.find("\n\n", sig)
                                                                   : bad_sig.find("\r\n\r\n", sig);
  ASSERT_NE(body, std::string::npos);
  char& c = bad_sig[body + 40];
  c = c == 'A' ? 'B' : 'A';
  EXPECT_FALSE(VerifySmime(bad_sig, Ca().cert_pem, &why));

  EXPECT_FALSE(VerifySmime(text, Ca().cert_pem, &why));  // not S/MIME at all
  EXPECT_NE(why.find("expected an S/MIME"), std::string::npos) << why;
}

TEST(SecurityDocuments, ADocumentSignedByAnotherCaDoesNotVerify) {
  const auto other = MakeCa(ValidForDays(1));
  std::string why;
  EXPECT_FALSE(VerifySmime(SignSmime("hello\n", other), Ca().cert_pem, &why));
  EXPECT_NE(why.find("another CA"), std::string::npos) << why;
  EXPECT_TRUE(VerifySmime(SignSmime("hello\n", other), other.cert_pem, &why)) << why;
}

TEST(SecurityDocuments, DomainRangesParseStrictly) {
  EXPECT_EQ(ParseDomainRange("0-232").max, 232);
  EXPECT_EQ(ParseDomainRange("7").min, 7);
  EXPECT_EQ(ParseDomainRange("7").max, 7);
  EXPECT_EQ(ParseDomainRange("200-210").min, 200);
  for (const char* bad : {"", "5-3", "0-233", "a-b", "-1", "1-", "1-2-3", " 1-2", "99999"})
    EXPECT_THROW(ParseDomainRange(bad), PkiError) << bad;
}

}  // namespace
}  // namespace vigil::security
