// DDS Security for a participant (OMG DDS Security 1.1), with the plugins
// built into Fast DDS: authentication DDS:Auth:PKI-DH (a certificate signed
// by the identity CA), access control DDS:Access:Permissions (a governance
// document and a permissions document, both signed by the permissions CA)
// and encryption DDS:Crypto:AES-GCM-GMAC. scripts/make-dds-security.sh DIR
// makes a test set (one CA for both roles; identities host, world, tool);
// docs/dds.md, "Security", says what each identity may do.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "cgda/config.h"

namespace cgda::dds {

// The six files of one participant's identity and permissions.
struct SecurityFiles {
  std::string identity;                         // the name the files are made for (host, world, tool)
  std::filesystem::path identity_ca;            // CA that signed every identity certificate (PEM)
  std::filesystem::path identity_certificate;   // this participant's certificate (PEM)
  std::filesystem::path private_key;            // its private key (PEM, unencrypted)
  std::filesystem::path permissions_ca;         // CA that signed governance and permissions (PEM)
  std::filesystem::path governance;             // signed governance document (S/MIME, .p7s)
  std::filesystem::path permissions;            // signed permissions of this identity (S/MIME, .p7s)

  // The files make-dds-security.sh writes for `identity` in `dir`:
  // ca.cert.pem (both CAs), IDENTITY.cert.pem, IDENTITY.key.pem,
  // governance.p7s, IDENTITY.permissions.p7s. A bad identity name is a
  // cgda::Error; the files are not looked at (see check()).
  static SecurityFiles in_folder(const std::filesystem::path& dir, const std::string& identity);

  // Reads a [dds.security] table: `dir` (default: env CGDA_SECURITY_DIR),
  // `identity`, and the six file keys above, each overriding the file of
  // `dir` and `identity` (relative paths from the config's folder). Every
  // file must exist: a missing one is a cgda::Error naming the file, the
  // key (or where its name came from) and the script that makes it.
  static SecurityFiles from_config(const Config& table);

  // A tool's --security-dir DIR / --identity NAME: nullopt when both are
  // empty (security off); else the files of NAME (default `default_identity`)
  // in DIR (default: env CGDA_SECURITY_DIR), checked. A missing folder or
  // file is a cgda::Error naming it and the option.
  static std::optional<SecurityFiles> from_options(const std::string& dir, const std::string& identity,
                                                   const std::string& default_identity);

  // Throws a cgda::Error for the first file that does not exist or cannot
  // be read, naming it, what it is for and `origin` (e.g. "--security-dir").
  void check(const std::string& origin) const;
};

// The folder named by env CGDA_SECURITY_DIR, if set and not empty.
std::optional<std::filesystem::path> security_dir_from_env();

}  // namespace cgda::dds
