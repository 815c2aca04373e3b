#pragma once
/// \file
/// A security directory: everything a secure set needs, made in one go.
///
///   DIR/ca/ca_cert.pem, ca/ca_key.pem            the CA (identities and documents)
///   DIR/governance.xml, governance.p7s            readable copy, signed document
///   DIR/participants/<name>/cert.pem, key.pem,    one identity per participant ('/' -> '_'),
///                           permissions.xml, .p7s and its permissions
///   DIR/external/<name>/                          a self-contained copy for a participant run
///                                                 outside `vigil launch` (+ participant.xml)
///
/// Directories are 0700 and keys 0600 from the moment they exist; the directory is built next to
/// DIR and renamed into place at the end, so a failure leaves nothing half-written.

#include <string>
#include <vector>

#include "services/security/access_grant.h"
#include "services/security/participant_files.h"
#include "services/security/pki.h"
#include "services/security/security_documents.h"

namespace vigil::security {

struct SecurityDirOptions {
  std::string dir;                    ///< the directory to create
  std::vector<AccessGrant> grants;    ///< one identity and permissions document each
  std::vector<std::string> external;  ///< participants (of `grants`) that also get a bundle
  Validity validity;                  ///< of the CA and of every certificate
  DomainRange domains;                ///< of the governance and the permissions
  bool overwrite = false;             ///< replace an existing non-empty `dir`
};

/// What CreateSecurityDir wrote (paths under the final directory).
struct SecurityDirSummary {
  std::string dir;
  std::vector<std::string> participants;  ///< in the order of the grants
  std::vector<std::string> bundles;       ///< DIR/external/<name> directories
};

/// Creates the directory of `options`. PkiError (nothing written) when the directory exists and
/// is not empty (unless `overwrite`), when a grant has a bad or duplicate participant name, when
/// an external name has no grant, or when a file cannot be written.
SecurityDirSummary CreateSecurityDir(const SecurityDirOptions& options);

/// Issues `grant.participant` a new certificate, key and permissions document with the CA of the
/// existing directory `dir` (adding it, or replacing its files: rotation). The new files are
/// written next to the old ones and swapped in with a rename. PkiError when `dir` has no CA.
void IssueIdentity(const std::string& dir, const AccessGrant& grant, const Validity& validity,
                   const DomainRange& domains = {});

/// The private key file mode and the directory mode.
inline constexpr unsigned kKeyMode = 0600, kDirMode = 0700, kPublicMode = 0644;

}  // namespace vigil::security
