// Private to the DDS tools: the participant a tool joins with, from its
// command line, the same way in every tool that takes them: --config's
// [dds] table (checked whole), then --domain, then --security-dir and
// --identity (which replace the config's [dds.security]).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/security.h"

namespace cgda::dds::tools {

inline ParticipantOptions participant_options(const std::string& config_file, const std::optional<int>& domain,
                                              const std::string& security_dir, const std::string& identity,
                                              const std::string& default_identity) {
  ParticipantOptions options;
  if (!config_file.empty()) {
    const auto config = Config::load(config_file);
    if (auto dds = config.optional_section("dds")) {
      options = ParticipantOptions::from_config(*dds);
      dds->check_all_used();
    }
  }
  if (domain) options.domain_id = domain;
  if (auto security = SecurityFiles::from_options(security_dir, identity, default_identity))
    options.security = security;
  return options;
}

// --security-dir and --identity, worded alike in every tool: `replaces`
// names the config table they replace, `default_identity` says which
// identity is taken without --identity.
inline void add_security_options(CLI::App& app, std::string& security_dir, std::string& identity,
                                 const std::string& replaces, const std::string& default_identity) {
  app.add_option("--security-dir", security_dir,
                 "Join a DDS Security domain with the files scripts/make-dds-security.sh made in DIR\n"
                 "(default: env CGDA_SECURITY_DIR when --identity is given); replaces " + replaces);
  app.add_option("--identity", identity,
                 "DDS Security identity in the security folder (default: " + default_identity + ")");
}

}  // namespace cgda::dds::tools
