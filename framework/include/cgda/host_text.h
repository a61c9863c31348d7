// What cgda-host prints about plugins and about a checked host: the plugin
// list, one plugin's description (plain or as docs/config.md's Markdown
// table) and the --check summary. Text, not printing, so that it is tested
// as a library piece and a tool other than cgda-host can say the same.
#pragma once

#include <string>
#include <vector>

#include "cgda/host.h"
#include "cgda/plugin.h"

namespace cgda {

// One line per plugin found: kind, name, version, library, summary.
std::string plugin_list_text(const std::vector<FoundPlugin>& found);

// The config table a plugin of `kind` takes its keys from, in words.
std::string plugin_table_text(PluginKind kind, const std::string& name);

// Kind, name, version, library, summary, table, the feature names it gives
// and its keys as an aligned table (type, default, unit, meaning).
std::string describe_text(const FoundPlugin& plugin);

// Its keys as a Markdown table, the form docs/config.md has them in
// (docs_test compares the two).
std::string describe_markdown(const FoundPlugin& plugin);

// `cgda-host --check`'s report of a host that was built: the action model,
// each plugin loaded with its table, which path serves each feature in the
// mind, the evaluation threads and the seed.
std::string check_text(const std::string& config_file, const Host& host);

}  // namespace cgda
