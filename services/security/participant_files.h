#pragma once
/// \file
/// Where one participant's security files are, and the Fast DDS participant properties that point
/// at them (plain name/value strings: services/dds turns them into a PropertyPolicy, `vigil
/// security init --external` into an XML profile, so both say the same thing).

#include <string>
#include <utility>
#include <vector>

namespace vigil::security {

/// Paths (absolute when the directory was given absolute) of what a participant loads.
struct ParticipantFiles {
  std::string identity_ca;     ///< CA certificate that issued the identities (PEM)
  std::string cert;            ///< the participant's identity certificate (PEM)
  std::string key;             ///< its private key (PEM, mode 0600)
  std::string permissions_ca;  ///< CA certificate that signed the documents (the same CA here)
  std::string governance;      ///< signed governance (S/MIME)
  std::string permissions;     ///< the participant's signed permissions (S/MIME)
};

/// "agent/2" -> "agent_2": the participant's directory name.
std::string DirNameOf(const std::string& participant);

/// The files of `participant` in a security directory made by CreateSecurityDir.
ParticipantFiles FilesFor(const std::string& dir, const std::string& participant);
/// The files of a self-contained bundle (DIR/external/<name>/: everything in one directory).
ParticipantFiles BundleFiles(const std::string& bundle_dir);

/// "file://" + absolute path, the URI form the Fast DDS builtin plugins read (they strip the
/// first 7 characters; a relative path would be relative to the process's working directory).
std::string FileUri(const std::string& path);

/// The `dds.sec.*` properties that enable PKI-DH authentication, Access-Permissions access control
/// and AES-GCM-GMAC cryptography with `files`.
std::vector<std::pair<std::string, std::string>> SecurityProperties(const ParticipantFiles& files);

/// A Fast DDS XML profiles document with one participant profile `profile_name` carrying
/// SecurityProperties(files), for a participant started outside `vigil launch`.
std::string ParticipantProfileXml(const ParticipantFiles& files, const std::string& profile_name);

}  // namespace vigil::security
