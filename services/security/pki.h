#pragma once
/// \file
/// The public-key infrastructure of a secure vigil set: EC P-256 keys, one self-signed CA (it
/// signs the identity certificates and the governance and permissions documents) and one
/// identity certificate per participant, subject O=vigil, OU=<role>, CN=<participant name>, whose
/// RFC 2253 form ("CN=agent/2,OU=agent,O=vigil") is what the permissions documents name. Fast DDS
/// PKI-DH accepts ECDSA-SHA256 certificates. Everything is PEM text: no OpenSSL type leaves
/// services/security.

#include <cstdint>
#include <ctime>
#include <stdexcept>
#include <string>

namespace vigil::security {

/// A failure to create, read or sign PKI material (bad participant name, unparsable PEM, an
/// OpenSSL error). The message says which input and what was expected.
class PkiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A certificate and its private key, both PEM.
struct Credential {
  std::string cert_pem;
  std::string key_pem;
};

/// Validity of a new certificate, as offsets in seconds from the time it is made. The default
/// start is 5 minutes in the past so that hosts whose clocks differ a little accept it; tests make
/// an expired (or not yet valid) certificate with offsets that are both negative (or positive).
struct Validity {
  std::int64_t not_before_s = -300;
  std::int64_t not_after_s = 365LL * 86400;
};

/// Valid from 5 minutes ago for `days` days; PkiError unless 1 <= days <= 36500.
Validity ValidForDays(int days);

/// Throws PkiError unless `name` can be a participant name: 1-64 characters out of letters,
/// digits, '/', '-', '_' and '.', starting with a letter. These names are a certificate's CN, a
/// DDS partition (where '*', '?' and '[' would be patterns) and a directory name.
void CheckParticipantName(const std::string& name);

/// The role part of a participant name: what precedes the first '/' ("agent" for "agent/2",
/// "world" for "world").
std::string RoleOf(const std::string& participant);

/// A new self-signed CA (O=vigil, CN=`common_name`): basicConstraints CA:TRUE, key usage
/// keyCertSign + cRLSign + digitalSignature (S/MIME signing of the documents needs the last). An
/// empty name becomes "vigil CA <UTC time> <8 hex digits>", so that two CAs (an old and a new one,
/// or two sets) are told apart in messages and in Fast DDS's "PermissionsCA differs" check.
Credential MakeCa(const Validity& validity, const std::string& common_name = "");

/// A new identity certificate for `participant` signed by `ca`: CA:FALSE, key usage
/// digitalSignature + keyAgreement, a fresh P-256 key.
Credential IssueCertificate(const Credential& ca, const std::string& participant,
                            const Validity& validity);

/// What a certificate says about itself.
struct CertInfo {
  std::string subject_rfc2253;  ///< "CN=agent/2,OU=agent,O=vigil"
  std::string issuer_rfc2253;
  std::string common_name;
  std::time_t not_before = 0, not_after = 0;
};
/// Parses a PEM certificate; PkiError when it is not one.
CertInfo ReadCertInfo(const std::string& cert_pem);

/// "2026-12-16T10:00:00": UTC, the xs:dateTime form of the permissions documents' validity.
std::string FormatUtc(std::time_t t);
/// Inverse of FormatUtc; false when `text` is not of that form.
bool ParseUtc(const std::string& text, std::time_t* out);

/// Compares two distinguished names in RFC 2253 form component by component, ignoring spaces
/// around each component, as Fast DDS's Access-Permissions plugin does.
bool SameSubject(const std::string& a, const std::string& b);

}  // namespace vigil::security
