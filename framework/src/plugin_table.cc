// plugin_table(): a plugin's config table checked against what the plugin
// declares (PluginDescription), before the plugin is made, so that a key it
// does not take fails with the plugin's keys and the plugin that would take
// it, and the sub-table layout ([strategy] + [strategy.oet]) is resolved in
// one place for the host and for plugins that make plugins.
#include "text.h"
#include "cgda/plugin.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/error.h"

namespace cgda {
namespace {

// The plugins found in the search paths, scanned only when a check needs
// them (another plugin's sub-table, an error message): a run whose tables
// are all in order loads no library it does not use.
class Catalog {
 public:
  Catalog(const PluginLoader& loader, PluginKind kind) : loader_(loader), kind_(kind) {}

  const std::vector<FoundPlugin>& all() {
    if (!all_) all_ = loader_.list();
    return *all_;
  }
  // Plugin `name` of this kind, or nullptr.
  const FoundPlugin* of_kind(std::string_view name) {
    for (const auto& p : all())
      if (p.info.kind == kind_ && p.name == name) return &p;
    return nullptr;
  }
  const FoundPlugin* of_other_kind(std::string_view name) {
    for (const auto& p : all())
      if (p.info.kind != kind_ && p.name == name) return &p;
    return nullptr;
  }
  std::vector<std::string> names() {
    std::vector<std::string> out;
    for (const auto& p : all())
      if (p.info.kind == kind_) out.push_back(p.name);
    return out;
  }

 private:
  const PluginLoader& loader_;
  PluginKind kind_;
  std::optional<std::vector<FoundPlugin>> all_;
};

const char* article(std::string_view word) {
  return !word.empty() && std::string_view("aeiou").find(word[0]) != std::string_view::npos ? "an" : "a";
}

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  return fmt::format("{}", fmt::join(items, sep));
}

// The first segment of every declared key ("wall.rows" -> "wall"), once each.
std::vector<std::string> top_level_keys(const PluginDescription& d) {
  std::vector<std::string> out;
  for (const auto& k : d.keys) {
    const std::string top = k.name.substr(0, k.name.find_first_of(".["));
    if (std::find(out.begin(), out.end(), top) == out.end()) out.push_back(top);
  }
  return out;
}

bool declares_below(const PluginDescription& d, const std::string& prefix) {
  return std::any_of(d.keys.begin(), d.keys.end(),
                     [&](const KeySpec& k) { return k.name.rfind(prefix + ".", 0) == 0; });
}

// Where a key of plugin `plugin` goes: its sub-table of `table`, or for an
// element of an array of tables ([[features]]), a table of its own.
std::string home_of(const Config& table, const std::string& plugin) {
  const std::string prefix = table.prefix();
  if (!prefix.empty() && prefix.back() == ']')
    return fmt::format("a [[{}]] table with plugin = \"{}\"", prefix.substr(0, prefix.rfind('[')), plugin);
  return fmt::format("[{}.{}]", prefix, plugin);
}

// The keys of `plugin` said the way the messages say them.
std::string keys_of(const FoundPlugin& plugin) {
  const auto keys = top_level_keys(plugin.description);
  return keys.empty() ? "it takes no keys" : "its keys: " + join(keys);
}

// `rel` (dotted, relative to `table`) is key `key` (relative to the plugin's
// table) of `plugin`: fails unless declared, naming who else takes it.
void check_key(const Config& table, const std::string& rel, const std::string& key, const FoundPlugin& plugin,
               Catalog& catalog) {
  const PluginDescription& d = plugin.description;
  if (find_key(d, key)) return;
  if (table.holds_table(rel) && declares_below(d, key)) {
    // A nested table whose keys are declared one by one ("wall.rows").
    for (const auto& k : table.present_keys(rel)) check_key(table, rel + "." + k, key + "." + k, plugin, catalog);
    return;
  }
  const char* kind = to_string(plugin.info.kind);
  std::string msg = fmt::format("{} '{}' takes no key '{}'", kind, plugin.name, internal::excerpt(key));
  std::vector<std::string> names;
  for (const auto& k : d.keys) names.push_back(k.name);
  if (auto near = internal::closest(key, names)) msg += fmt::format(" (did you mean '{}'?)", *near);
  msg += fmt::format(" ({})", keys_of(plugin));
  std::vector<std::string> takers;
  for (const auto& p : catalog.all())
    if (p.info.kind == plugin.info.kind && p.name != plugin.name && find_key(p.description, key))
      takers.push_back(p.name);
  if (takers.size() == 1) {
    msg += fmt::format("; {} '{}' takes it: put it in {}", kind, takers[0], home_of(table, takers[0]));
  } else if (!takers.empty()) {
    std::vector<std::string> homes;
    for (const auto& t : takers) homes.push_back(home_of(table, t));
    msg += fmt::format("; {} plugins {} take it: put it in {}", kind, join(takers), join(homes, " or "));
  }
  table.fail(rel, msg);
}

// The sub-table `sub` of `table` holds keys of `plugin`.
void check_sub_table(const Config& table, const std::string& sub, const FoundPlugin& plugin, Catalog& catalog) {
  for (const auto& k : table.present_keys(sub)) {
    const std::string rel = sub + "." + k;
    if (k == "plugin")
      table.fail(rel, fmt::format("the plugin is chosen by '{}.plugin'; [{}.{}] holds only {} '{}''s own keys",
                                  table.prefix(), table.prefix(), sub, to_string(plugin.info.kind), plugin.name));
    check_key(table, rel, k, plugin, catalog);
  }
}

}  // namespace

Config plugin_table(const PluginLoader& loader, PluginKind kind, const Config& table,
                    const std::vector<std::string>& host_keys) {
  const std::string name = table.get_string("plugin");
  if (name.empty()) table.fail("plugin", "expected a plugin name, found an empty string");
  const FoundPlugin own = [&] {
    try {
      return loader.find(kind, name);
    } catch (const Error& e) {
      table.fail("plugin", e.what());
    }
  }();
  const char* kind_name = to_string(kind);
  Catalog catalog(loader, kind);
  bool merged = false;
  for (const auto& key : table.present_keys()) {
    if (key == "plugin" || std::find(host_keys.begin(), host_keys.end(), key) != host_keys.end()) continue;
    // A sub-table the plugin does not declare as a key of its own: a
    // plugin's own keys ([strategy.oet]).
    if (table.holds_table(key) && !find_key(own.description, key) && !declares_below(own.description, key)) {
      if (key == name) {
        check_sub_table(table, key, own, catalog);
        merged = true;
        continue;
      }
      if (const FoundPlugin* other = catalog.of_kind(key)) {
        // Another plugin's options, kept so that switching `plugin` (--set
        // strategy.plugin=iet) runs the same config; this plugin reads none.
        check_sub_table(table, key, *other, catalog);
        table.mark_read(key);
        continue;
      }
      std::string msg;
      if (const FoundPlugin* elsewhere = catalog.of_other_kind(key))
        msg = fmt::format("'{}' is {} {} plugin, not {} {} plugin", key, article(to_string(elsewhere->info.kind)),
                          to_string(elsewhere->info.kind), article(kind_name), kind_name);
      else
        msg = fmt::format("names no {} plugin ({} plugins: {})", kind_name, kind_name, join(catalog.names()));
      msg += fmt::format(", and {} '{}' takes no table '{}' ({})", kind_name, name, internal::excerpt(key), keys_of(own));
      std::vector<std::string> candidates = catalog.names();
      const auto own_keys = top_level_keys(own.description);
      candidates.insert(candidates.end(), own_keys.begin(), own_keys.end());
      if (auto near = internal::closest(key, candidates)) msg += fmt::format("; did you mean '{}'?", *near);
      table.fail(key, msg);
    }
    check_key(table, key, key, own, catalog);
  }
  if (!merged) return table;
  // A key both tables hold ([optimizer] and [optimizer.sst]) is said twice:
  // an error naming both places, after `extends` made one config of the
  // files, so that neither value is ignored without a word. A --set of one
  // of them is the user's word for this run: it wins, and is read and
  // checked like any value (the other copy is dropped).
  const auto top = table.present_keys();
  Config document = table;  // a handle on the same document
  for (const auto& k : table.present_keys(name)) {
    if (std::find(top.begin(), top.end(), k) == top.end()) continue;
    const std::string own_key = name + "." + k;
    const bool top_set = table.from_set(k), own_set = table.from_set(own_key);
    if (top_set && !own_set) {
      document.remove(own_key);
    } else if (own_set && !top_set) {
      table.mark_read(k);
    } else {
      table.fail(k, fmt::format("also given as '{}' ({}): {} '{}' would read only one of them; give the key in one "
                                "table ([{}] for every {} plugin, [{}] for '{}' alone){}",
                                table.prefix() + "." + own_key, table.where(own_key), kind_name, name,
                                table.prefix(), kind_name, table.prefix() + "." + name, name,
                                top_set ? ", or --set it once" : ""));
    }
  }
  // A sub-table left empty by a --set is still the plugin's, not unknown.
  if (table.present_keys(name).empty()) table.mark_read(name);
  return table.merged_with(name);
}

}  // namespace cgda
