#pragma once
/// \file
/// The two documents DDS Security's Access-Permissions plugin reads, and their S/MIME signatures:
/// the governance (one for the set: what is protected, and how) and one permissions document per
/// participant (which topics it may publish and subscribe to, in which partitions). Both are
/// signed by the set's CA as `openssl smime -sign -text` does: detached, text/plain, which is what
/// Fast DDS checks with SMIME_read_PKCS7 + PKCS7_verify(..., PKCS7_TEXT).

#include <ctime>
#include <optional>
#include <string>

#include "services/security/access_grant.h"
#include "services/security/pki.h"

namespace vigil::security {

/// The DDS domain ids the documents cover (inclusive).
struct DomainRange {
  int min = 0;
  int max = 232;
};
/// Parses "A-B" (0 <= A <= B <= 232) or a single id "A"; PkiError naming `what` otherwise.
DomainRange ParseDomainRange(const std::string& text, const std::string& what = "--domains");

/// `text` with &, <, >, " and ' replaced by entities.
std::string XmlEscape(const std::string& text);

/// The governance: one domain rule over `domains`; unauthenticated participants not allowed, join
/// access control on, discovery, liveliness and RTPS protection ENCRYPT; one topic rule for every
/// topic ("*") with discovery and liveliness protection, read and write access control, metadata
/// and data protection ENCRYPT.
std::string GovernanceXml(const DomainRange& domains);

/// The permissions of one participant: one grant for `subject_rfc2253` valid over
/// [not_before, not_after], allowing over `domains` the publication of `grant.publish` in the one
/// partition named like the participant (how readers check a sample's source stamp) and the
/// subscription to `grant.subscribe` in any partition ("*"); everything else denied. An empty
/// publish or subscribe list is left out.
std::string PermissionsXml(const AccessGrant& grant, const std::string& subject_rfc2253,
                           std::time_t not_before, std::time_t not_after,
                           const DomainRange& domains);

/// `text` signed by `signer` (a CA credential), as a detached text/plain S/MIME message.
std::string SignSmime(const std::string& text, const Credential& signer);

/// The signed text of `smime` when its signature verifies against the one trusted certificate
/// `ca_cert_pem` (the same check as Fast DDS, including the CA's validity); otherwise nullopt and
/// `*why` says what failed (not S/MIME, signature or digest wrong, signer not the CA).
std::optional<std::string> VerifySmime(const std::string& smime, const std::string& ca_cert_pem,
                                       std::string* why);

}  // namespace vigil::security
