#include "cgda/dds/security.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <system_error>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "cgda/dds/participant_qos.h"
#include "cgda/error.h"

namespace cgda::dds {

namespace fs = std::filesystem;

namespace {

constexpr const char* kScript = "scripts/make-dds-security.sh";

// One file of SecurityFiles: its config key, what it is, and the member.
struct FileKey {
  const char* key;
  const char* what;
  fs::path SecurityFiles::*member;
};

const std::vector<FileKey>& file_keys() {
  static const std::vector<FileKey> keys = {
      {"identity_ca", "identity CA certificate", &SecurityFiles::identity_ca},
      {"identity_certificate", "identity certificate", &SecurityFiles::identity_certificate},
      {"private_key", "private key", &SecurityFiles::private_key},
      {"permissions_ca", "permissions CA certificate", &SecurityFiles::permissions_ca},
      {"governance", "signed governance document", &SecurityFiles::governance},
      {"permissions", "signed permissions document", &SecurityFiles::permissions},
  };
  return keys;
}

void check_identity(const std::string& identity) {
  bool ok = !identity.empty();
  for (char c : identity) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  require(ok, "DDS security identity: expected a name of letters, digits, '_' and '-' (host, world, tool), found '" +
                  identity + "'");
}

// Empty when `file` is a readable regular file, else why not.
std::string unusable(const fs::path& file) {
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (ec || !fs::exists(status)) return "does not exist";
  if (!fs::is_regular_file(status)) return "is not a regular file";
  std::ifstream in(file, std::ios::binary);
  if (!in.good()) return "cannot be read";
  return {};
}

std::string file_uri(const fs::path& file) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(file, ec);
  return "file://" + (ec ? file : absolute).string();
}

}  // namespace

std::optional<fs::path> security_dir_from_env() {
  const char* env = std::getenv("CGDA_SECURITY_DIR");
  if (env == nullptr || *env == '\0') return std::nullopt;
  return fs::path(env);
}

SecurityFiles SecurityFiles::in_folder(const fs::path& dir, const std::string& identity) {
  check_identity(identity);
  SecurityFiles files;
  files.identity = identity;
  files.identity_ca = dir / "ca.cert.pem";
  files.identity_certificate = dir / (identity + ".cert.pem");
  files.private_key = dir / (identity + ".key.pem");
  files.permissions_ca = dir / "ca.cert.pem";
  files.governance = dir / "governance.p7s";
  files.permissions = dir / (identity + ".permissions.p7s");
  return files;
}

SecurityFiles SecurityFiles::from_config(const Config& table) {
  // Which file keys the table sets itself: the others come from dir and identity.
  std::vector<bool> explicit_key;
  bool all_explicit = true;
  for (const auto& k : file_keys()) {
    explicit_key.push_back(table.has(k.key));
    all_explicit = all_explicit && explicit_key.back();
  }
  std::string identity;
  if (table.has("identity") || !all_explicit) {
    identity = table.get_string("identity");
    try {
      check_identity(identity);
    } catch (const Error& e) {
      table.fail("identity", e.what());
    }
  }
  std::optional<fs::path> dir;
  std::string dir_origin;
  if (table.has("dir")) {
    dir = table.get_path("dir", false);
    dir_origin = "key '" + table.prefix() + ".dir'";
  } else if (auto env = security_dir_from_env()) {
    dir = *env;
    dir_origin = "the environment variable CGDA_SECURITY_DIR";
  }
  if (!all_explicit) {
    if (!dir)
      table.fail("dir", std::string("expected the folder of the DDS security files: set `dir` or the environment "
                                    "variable CGDA_SECURITY_DIR (") +
                            kScript + " DIR makes them)");
    std::error_code ec;
    if (!fs::is_directory(*dir, ec))
      table.fail(table.has("dir") ? "dir" : "identity",
                 "the DDS security folder '" + dir->string() + "' (from " + dir_origin + ") is not a folder (" +
                     kScript + " " + dir->string() + " makes it)");
  }

  SecurityFiles files = dir ? in_folder(*dir, identity.empty() ? "none" : identity) : SecurityFiles{};
  files.identity = identity;
  for (std::size_t i = 0; i < file_keys().size(); ++i) {
    const auto& k = file_keys()[i];
    fs::path& file = files.*k.member;
    if (explicit_key[i]) {
      file = table.get_path(k.key, false);
      if (const std::string why = unusable(file); !why.empty())
        table.fail(k.key, "the " + std::string(k.what) + " '" + file.string() + "' " + why);
    } else if (const std::string why = unusable(file); !why.empty()) {
      // The identity picks the file in the folder (or the key names another).
      table.fail("identity", "the " + std::string(k.what) + " '" + file.string() + "' of identity '" + identity +
                                 "' " + why + " (the folder is from " + dir_origin + "; " + kScript + " " +
                                 dir->string() + " makes the files of host, world and tool; key '" + k.key +
                                 "' names another file)");
    }
  }
  return files;
}

std::optional<SecurityFiles> SecurityFiles::from_options(const std::string& dir, const std::string& identity,
                                                        const std::string& default_identity) {
  if (dir.empty() && identity.empty()) return std::nullopt;
  std::optional<fs::path> folder = dir.empty() ? security_dir_from_env() : std::optional<fs::path>(dir);
  const std::string origin = dir.empty() ? "the environment variable CGDA_SECURITY_DIR" : "--security-dir";
  require(folder.has_value(), std::string("--identity ") + identity +
                                  ": expected the folder of the DDS security files in --security-dir DIR or the "
                                  "environment variable CGDA_SECURITY_DIR (" + kScript + " DIR makes them)");
  std::error_code ec;
  require(fs::is_directory(*folder, ec), "DDS security folder '" + folder->string() + "' (from " + origin +
                                             ") is not a folder (" + kScript + " " + folder->string() + " makes it)");
  const std::string name = identity.empty() ? default_identity : identity;
  SecurityFiles files;
  try {
    files = in_folder(*folder, name);
  } catch (const Error& e) {
    throw Error(std::string("--identity: ") + e.what());
  }
  files.check(origin + " '" + folder->string() + "', --identity " + name);
  return files;
}

void SecurityFiles::check(const std::string& origin) const {
  for (const auto& k : file_keys()) {
    const fs::path& file = this->*k.member;
    if (const std::string why = unusable(file); !why.empty())
      throw Error("DDS security (" + origin + "): the " + k.what + " '" + file.string() + "' " + why + " (" +
                  kScript + " DIR makes the files of identities host, world and tool)");
  }
}

void add_security_properties(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& properties = qos.properties().properties();
  const auto set = [&](const std::string& name, const std::string& value) { properties.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(files.identity_certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file_uri(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", file_uri(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file_uri(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace cgda::dds
