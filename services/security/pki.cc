#include "services/security/pki.h"

#include <openssl/bn.h>
#include <openssl/ec.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <cctype>
#include <cstdio>
#include <vector>

#include "services/security/openssl_util.h"

namespace vigil::security {
namespace {

ossl::Key NewKey() {
  ossl::Key key(EVP_EC_gen("P-256"));
  if (!key) throw PkiError("cannot generate an EC P-256 key: " + ossl::Errors());
  return key;
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw PkiError(what + ": " + ossl::Errors());
}

void AddExtension(X509* cert, X509V3_CTX* ctx, int nid, const char* value) {
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, ctx, nid, value);
  Require(ext != nullptr, std::string("cannot make the certificate extension ") + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  Require(ok == 1, std::string("cannot add the certificate extension ") + value);
}

/// A 127-bit random serial number (positive, as RFC 5280 asks).
void SetRandomSerial(X509* cert) {
  BIGNUM* bn = BN_new();
  Require(bn && BN_rand(bn, 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) == 1,
          "cannot draw a serial number");
  ASN1_INTEGER* serial = BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert));
  BN_free(bn);
  Require(serial != nullptr, "cannot set the serial number");
}

ossl::Cert NewCert(const std::vector<std::pair<const char*, std::string>>& subject,
                   EVP_PKEY* subject_key, const Validity& v) {
  if (v.not_after_s <= v.not_before_s)
    throw PkiError("certificate validity: expected not_after after not_before");
  ossl::Cert cert(X509_new());
  Require(cert != nullptr, "cannot allocate a certificate");
  Require(X509_set_version(cert.get(), X509_VERSION_3) == 1, "cannot set version 3");
  SetRandomSerial(cert.get());
  Require(X509_gmtime_adj(X509_getm_notBefore(cert.get()), static_cast<long>(v.not_before_s)) &&
              X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(v.not_after_s)),
          "cannot set the validity");
  X509_NAME* name = X509_get_subject_name(cert.get());
  for (const auto& [field, value] : subject) {
    Require(X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                       reinterpret_cast<const unsigned char*>(value.c_str()), -1,
                                       -1, 0) == 1,
            std::string("cannot set the subject's ") + field);
  }
  Require(X509_set_pubkey(cert.get(), subject_key) == 1, "cannot set the public key");
  return cert;
}

/// Sets `cert`'s issuer and extensions (basic constraints, key usage, subject and authority key
/// ids) and signs it with `issuer_key` (ECDSA-SHA256). For a self-signed CA, issuer == cert.
void SignBy(X509* cert, X509* issuer, EVP_PKEY* issuer_key, const char* basic_constraints,
            const char* key_usage) {
  Require(X509_set_issuer_name(cert, X509_get_subject_name(issuer)) == 1, "cannot set the issuer");
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  AddExtension(cert, &ctx, NID_basic_constraints, basic_constraints);
  AddExtension(cert, &ctx, NID_key_usage, key_usage);
  AddExtension(cert, &ctx, NID_subject_key_identifier, "hash");
  AddExtension(cert, &ctx, NID_authority_key_identifier, "keyid:always");
  Require(X509_sign(cert, issuer_key, EVP_sha256()) > 0, "cannot sign the certificate");
}

std::string NameRfc2253(const X509_NAME* name) {
  auto b = ossl::MemOut();
  X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return ossl::Contents(b.get());
}

std::time_t ToTime(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) throw PkiError("certificate: unreadable validity time");
  return timegm(&tm);
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(' ');
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(' ') - b + 1);
}

std::vector<std::string> Components(const std::string& dn) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = dn.find(',', start);
    out.push_back(Trim(dn.substr(start, comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

Validity ValidForDays(int days) {
  if (days < 1 || days > 36500)
    throw PkiError("validity: expected 1 to 36500 days, got " + std::to_string(days));
  return {-300, static_cast<std::int64_t>(days) * 86400};
}

void CheckParticipantName(const std::string& name) {
  bool ok = !name.empty() && name.size() <= 64 && std::isalpha(static_cast<unsigned char>(name[0]));
  for (const char c : name) {
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '/' || c == '-' || c == '_' ||
                c == '.');
  }
  if (!ok)
    throw PkiError(
        "participant name '" + name +
        "': expected 1-64 letters, digits, '/', '-', '_' or '.', starting with a letter");
}

std::string RoleOf(const std::string& participant) {
  return participant.substr(0, participant.find('/'));
}

Credential MakeCa(const Validity& validity, const std::string& common_name) {
  std::string name = common_name;
  if (name.empty()) {
    unsigned char tag[4];
    Require(RAND_bytes(tag, sizeof tag) == 1, "cannot draw the CA's name tag");
    char hex[9];
    std::snprintf(hex, sizeof hex, "%02x%02x%02x%02x", tag[0], tag[1], tag[2], tag[3]);
    name = "vigil CA " + FormatUtc(std::time(nullptr)) + " " + hex;
  }
  auto key = NewKey();
  auto cert = NewCert({{"O", "vigil"}, {"CN", name}}, key.get(), validity);
  SignBy(cert.get(), cert.get(), key.get(), "critical,CA:TRUE",
         "critical,keyCertSign,cRLSign,digitalSignature");
  return {ossl::CertPem(cert.get()), ossl::KeyPem(key.get())};
}

Credential IssueCertificate(const Credential& ca, const std::string& participant,
                            const Validity& validity) {
  CheckParticipantName(participant);
  auto ca_cert = ossl::ReadCert(ca.cert_pem);
  auto ca_key = ossl::ReadKey(ca.key_pem);
  if (!ca_cert) throw PkiError("CA certificate: expected a PEM certificate");
  if (!ca_key) throw PkiError("CA private key: expected a PEM private key");
  if (X509_check_private_key(ca_cert.get(), ca_key.get()) != 1)
    throw PkiError("CA private key: expected the key of the CA certificate");
  auto key = NewKey();
  auto cert = NewCert({{"O", "vigil"}, {"OU", RoleOf(participant)}, {"CN", participant}}, key.get(),
                      validity);
  SignBy(cert.get(), ca_cert.get(), ca_key.get(), "critical,CA:FALSE",
         "critical,digitalSignature,keyAgreement");
  return {ossl::CertPem(cert.get()), ossl::KeyPem(key.get())};
}

CertInfo ReadCertInfo(const std::string& cert_pem) {
  auto cert = ossl::ReadCert(cert_pem);
  if (!cert) throw PkiError("expected a PEM certificate: " + ossl::Errors());
  CertInfo info;
  info.subject_rfc2253 = NameRfc2253(X509_get_subject_name(cert.get()));
  info.issuer_rfc2253 = NameRfc2253(X509_get_issuer_name(cert.get()));
  const X509_NAME* subject = X509_get_subject_name(cert.get());
  const int at = X509_NAME_get_index_by_NID(subject, NID_commonName, -1);
  if (at >= 0) {
    const ASN1_STRING* cn = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(subject, at));
    unsigned char* utf8 = nullptr;
    const int n = ASN1_STRING_to_UTF8(&utf8, cn);
    if (n >= 0) info.common_name.assign(reinterpret_cast<char*>(utf8), static_cast<std::size_t>(n));
    OPENSSL_free(utf8);
  }
  info.not_before = ToTime(X509_get0_notBefore(cert.get()));
  info.not_after = ToTime(X509_get0_notAfter(cert.get()));
  return info;
}

std::string FormatUtc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

bool ParseUtc(const std::string& text, std::time_t* out) {
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  if (end == nullptr || *end != '\0') return false;
  *out = timegm(&tm);
  return true;
}

bool SameSubject(const std::string& a, const std::string& b) {
  return Components(a) == Components(b);
}

}  // namespace vigil::security
