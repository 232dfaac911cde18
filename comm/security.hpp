// DDS Security for one participant (docs/security.md): the files of one identity in a
// security folder that `wadc security init` made, checked before Fast DDS sees them, and the
// participant properties that switch on Fast DDS's built-in plugins (PKI-DH authentication,
// Access-Permissions, AES-GCM-GMAC). No Fast DDS header here: the processes' options and the
// launcher include it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace wadc::comm {

// Which identity of which security folder a participant takes; no folder: no security.
struct SecureIdentity {
  SecureIdentity() = default;
  SecureIdentity(std::string dir_, std::string identity_ = "")  // NOLINT: {dir} reads well
      : dir(std::move(dir_)), identity(std::move(identity_)) {}
  std::string dir;       // empty: a plain participant
  std::string identity;  // empty: the participant's own name
  bool enabled() const { return !dir.empty(); }
};

// Where one identity's files lie in a security folder. The CA and the governance are the
// folder's; certificate, key and permissions are the identity's (identities/<name>/).
struct SecurityFiles {
  std::string ca_certificate;
  std::string governance;
  std::string certificate;
  std::string private_key;
  std::string permissions;
};
SecurityFiles SecurityFilesOf(const std::string& dir, const std::string& identity);

// Throws InputError naming the file and what was expected: a missing or unreadable file, a
// certificate that is no PEM X.509 certificate, not the CA's or out of its validity, a key
// that is not the certificate's, a governance or permissions document that is not S/MIME
// signed by the folder's CA. What passes here Fast DDS can load.
void CheckSecurityFiles(const SecurityFiles& files);

// The subject of a certificate as Fast DDS compares it with a permissions grant (RFC 2253,
// "CN=area-3,O=wadc-dds"). Throws InputError naming the file.
std::string SubjectName(const std::string& certificate_file);

// The participant properties (name, value) of the built-in plugins for these files.
std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& files);

}  // namespace wadc::comm
