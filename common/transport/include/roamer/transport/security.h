#pragma once
// DDS-Security identity files of a participant (OMG DDS-Security 1.1 builtin plugins:
// PKI-DH authentication, Access-Permissions access control, AES-GCM-GMAC crypto) and their checks.
//
// Where the files come from (the environment, so that systemd units set them in an
// EnvironmentFile): each of ROAMER_SEC_IDENTITY_CA, ROAMER_SEC_CERT, ROAMER_SEC_KEY,
// ROAMER_SEC_PERMISSIONS_CA, ROAMER_SEC_GOVERNANCE, ROAMER_SEC_PERMISSIONS (a path or a file: URI)
// if set, else the layout of tools/security/roamer_provision under ROAMER_SECURITY_DIR:
//   identity_ca.pem, permissions_ca.pem, governance.p7s, [identity_crl.pem],
//   <identity>/cert.pem, <identity>/key.pem, <identity>/permissions.p7s.
// The identity is ROAMER_SEC_IDENTITY if set, else the one the caller names (a service's name).
//
// The checks run before the participant exists, so that a bad file is one clear line at start-up
// rather than a participant that Fast DDS refuses with a log line among many.
#include <string>

namespace roamer::transport {

struct SecurityFiles {
  std::string identity;      ///< identity name (directory under ROAMER_SECURITY_DIR)
  std::string identity_ca;   ///< PEM, the CA that signs identity certificates
  std::string certificate;   ///< PEM, this participant's certificate
  std::string private_key;   ///< PEM, this participant's private key (unencrypted, mode 0400/0600)
  std::string identity_crl;  ///< PEM CRL of the identity CA; empty if none
  std::string permissions_ca;  ///< PEM, the CA that signs governance and permissions
  std::string governance;      ///< S/MIME signed governance document
  std::string permissions;     ///< S/MIME signed permissions document of this identity
};

/// True if any ROAMER_SECURITY_DIR / ROAMER_SEC_* variable is set.
bool SecurityEnvironmentSet();

/// The files for `identity` from the environment; throws TransportError naming what is missing.
SecurityFiles ResolveSecurityFiles(const std::string& identity);

/// Every file readable; the key not readable by group or others and matching the certificate; the
/// certificate valid now and signed by the identity CA (and not in the CRL); governance and
/// permissions signed by the permissions CA. Throws TransportError with the file and the reason.
void CheckSecurityFiles(const SecurityFiles& files);

}  // namespace roamer::transport
