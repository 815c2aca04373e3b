// services/security/pki: CA and identity certificates, names and times.
#include "services/security/pki.h"

#include <gtest/gtest.h>

namespace vigil::security {
namespace {

const Credential& Ca() {
  static const Credential ca = MakeCa(ValidForDays(30));
  return ca;
}

TEST(Pki, IdentitySubjectIsRoleAndNameUnderVigilInRfc2253Form) {
  const auto id = IssueCertificate(Ca(), "agent/2", ValidForDays(10));
  const auto info = ReadCertInfo(id.cert_pem);
  EXPECT_EQ(info.subject_rfc2253, "CN=agent/2,OU=agent,O=vigil");
  EXPECT_EQ(info.common_name, "agent/2");
  EXPECT_EQ(info.issuer_rfc2253, ReadCertInfo(Ca().cert_pem).subject_rfc2253);
  EXPECT_EQ(
      ReadCertInfo(IssueCertificate(Ca(), "sensor/1-3", ValidForDays(1)).cert_pem).subject_rfc2253,
      "CN=sensor/1-3,OU=sensor,O=vigil");
  EXPECT_EQ(ReadCertInfo(IssueCertificate(Ca(), "world", ValidForDays(1)).cert_pem).subject_rfc2253,
            "CN=world,OU=world,O=vigil");
}

TEST(Pki, CaIsSelfSignedWithAUniqueName) {
  const auto info = ReadCertInfo(Ca().cert_pem);
  EXPECT_EQ(info.subject_rfc2253, info.issuer_rfc2253);
  EXPECT_NE(info.subject_rfc2253.find(",O=vigil"), std::string::npos) << info.subject_rfc2253;
  EXPECT_NE(ReadCertInfo(MakeCa(ValidForDays(1)).cert_pem).subject_rfc2253, info.subject_rfc2253);
  EXPECT_EQ(ReadCertInfo(MakeCa(ValidForDays(1), "test CA").cert_pem).subject_rfc2253,
            "CN=test CA,O=vigil");
}

TEST(Pki, ValidityOffsetsAreThoseAsked) {
  const std::time_t before = std::time(nullptr);
  const auto expired = ReadCertInfo(IssueCertificate(Ca(), "agent/1", {-7200, -3600}).cert_pem);
  const std::time_t after = std::time(nullptr);
  EXPECT_GE(expired.not_before, before - 7200);
  EXPECT_LE(expired.not_before, after - 7200);
  EXPECT_EQ(expired.not_after - expired.not_before, 3600);
  const auto days = ReadCertInfo(IssueCertificate(Ca(), "agent/1", ValidForDays(3)).cert_pem);
  EXPECT_EQ(days.not_after - days.not_before, 3 * 86400 + 300);
  EXPECT_THROW(IssueCertificate(Ca(), "agent/1", {10, 10}), PkiError);
  EXPECT_THROW(ValidForDays(0), PkiError);
  EXPECT_THROW(ValidForDays(36501), PkiError);
}

TEST(Pki, KeysAreFreshP256KeysInPem) {
  const auto a = IssueCertificate(Ca(), "agent/1", ValidForDays(1));
  const auto b = IssueCertificate(Ca(), "agent/1", ValidForDays(1));
  EXPECT_NE(a.key_pem, b.key_pem);
  EXPECT_EQ(a.key_pem.rfind("-----BEGIN PRIVATE KEY-----", 0), 0u);
  EXPECT_EQ(a.cert_pem.rfind("-----BEGIN CERTIFICATE-----", 0), 0u);
}

TEST(Pki, ParticipantNamesThatCouldBePatternsOrPathsAreRefused) {
  for (const char* ok : {"world", "agent/2", "sensor/1-3", "observer/me.2", "a_b"})
    EXPECT_NO_THROW(CheckParticipantName(ok)) << ok;
  for (const char* bad : {"", "agent/*", "agent?", "a[1]", "1agent", "/x", "a b", "a,b", "a=b"})
    EXPECT_THROW(CheckParticipantName(bad), PkiError) << bad;
  EXPECT_THROW(CheckParticipantName(std::string(65, 'a')), PkiError);
  EXPECT_THROW(IssueCertificate(Ca(), "agent/*", ValidForDays(1)), PkiError);
  EXPECT_EQ(RoleOf("agent/2"), "agent");
  EXPECT_EQ(RoleOf("launcher"), "launcher");
}

TEST(Pki, BadCaMaterialIsRefused) {
  EXPECT_THROW(IssueCertificate({"junk", Ca().key_pem}, "agent/1", ValidForDays(1)), PkiError);
  const auto other = MakeCa(ValidForDays(1));
  EXPECT_THROW(IssueCertificate({Ca().cert_pem, other.key_pem}, "agent/1", ValidForDays(1)),
               PkiError);
  EXPECT_THROW(ReadCertInfo("-----BEGIN CERTIFICATE-----\nAAAA\n-----END CERTIFICATE-----\n"),
               PkiError);
}

TEST(Pki, UtcTimesRoundTripAndSubjectsCompareLikeFastDds) {
  std::time_t t = 0;
  ASSERT_TRUE(ParseUtc("2026-12-16T10:00:00", &t));
  EXPECT_EQ(FormatUtc(t), "2026-12-16T10:00:00");
  EXPECT_EQ(t, 1797415200);
  EXPECT_FALSE(ParseUtc("2026-12-16T10:00:00Z", &t));
  EXPECT_FALSE(ParseUtc("2026-12-16", &t));
  EXPECT_TRUE(SameSubject("CN=agent/2,OU=agent,O=vigil", " CN=agent/2, OU=agent , O=vigil"));
  EXPECT_FALSE(SameSubject("CN=agent/2,OU=agent,O=vigil", "CN=agent/1,OU=agent,O=vigil"));
  EXPECT_FALSE(SameSubject("CN=agent/2,OU=agent,O=vigil", "OU=agent,CN=agent/2,O=vigil"));
  EXPECT_FALSE(SameSubject("CN=agent/2,OU=agent,O=vigil", "CN=agent/2,OU=agent"));
}

}  // namespace
}  // namespace vigil::security
