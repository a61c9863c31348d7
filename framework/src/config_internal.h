// Config's internals, shared by its parts: config_load.cc (parsing and
// `extends`), config_set.cc (--set), config_get.cc (the typed getters) and
// config_keys.cc (which keys were asked for and read, positions in
// messages, the unread-key check). Not installed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "cgda/config.h"

namespace cgda {

// The document all views of one config share, plus what was asked of it:
// `used` holds the dotted paths of present keys somebody read (so that the
// rest can be reported as unknown), `known` every key name asked for at each
// level, present or not (for "known keys here" and "did you mean").
struct Config::State {
  toml::table root;
  std::string source = "<empty>";
  std::filesystem::path base_dir;
  std::set<std::string> used;
  std::map<std::string, std::vector<std::string>> known;
  std::set<std::string> overrides;  // dotted paths given with --set
  std::mutex mutex;
};

namespace config_internal {

// One step of a dotted path: a key, optionally followed by an array index
// ("features[1]" = element 1 of the array 'features').
struct Segment {
  std::string key;
  std::optional<std::size_t> index;
};


// A key resolved relative to a view: the node (nullptr if absent) and the
// dotted path of the key and of its parent table.
struct Lookup {
  const toml::node* node = nullptr;
  std::string full;
  std::string parent;
  std::string leaf;
};


// "a" + "b" -> "a.b" (either may be empty).
std::string join(const std::string& prefix, std::string_view key);
// Splits "a.b[2].c" into segments; malformed paths yield nullopt.
std::optional<std::vector<Segment>> split_path(std::string_view path);
// An integer as the config wrote it: decimal, or 0x / 0o / 0b as in the file.
std::string as_written(const toml::value<std::int64_t>& value);
// "integer 3", "string \"x\"", "table", ...: what a node is, for messages
// (a long string cut to an excerpt).
std::string describe(const toml::node& node);
// "FILE:LINE:COL" of a node (its own file when merged from an extended one).
std::string position(const std::string& source, const toml::source_region& region);
// Keys of a table in file order (keys created by --set come last).
std::vector<std::pair<std::string, const toml::node*>> ordered(const toml::table& table);
// The table a dotted prefix names below the root (nullptr if gone).
toml::table* find_table(toml::table& root, const std::string& prefix);
// "a.b.c" -> {"a.b", "c"}.
std::pair<std::string, std::string> split_last(const std::string& full);

// `key` (maybe dotted) below `prefix`; records it as known, not as read.
Lookup resolve(Config::State& s, const std::string& prefix, std::string_view key);
// Marks a present key (and the tables on its way) as read.
void mark_used(Config::State& s, const std::string& full);
// The --set path that covers `full` (the key itself or a table or array
// above it), if any.
std::optional<std::string> override_of(const Config::State& s, const std::string& full);
// Records that `key` below `prefix` was asked for (Config::queries()).
void note_query(const Config::State& s, const std::string& prefix, std::string_view key, std::string type,
                std::optional<std::string> def = std::nullopt);
// Records that `key` below `prefix` was asked by has(): the code goes on
// without it, so it is optional.
void note_probe(const Config::State& s, const std::string& prefix, std::string_view key);
// Records that the table `prefix` was read as names (Config::keys()).
void note_name_table(const Config::State& s, const std::string& prefix);
std::string quoted(const std::string& text);

// Returns the node of a present key and marks it used; nullptr if absent.
// Kept outside the class so that every getter shares one path.
template <class F>
auto with_node(Config::State& s, const std::string& prefix, std::string_view key, F&& f) {
  std::unique_lock lock(s.mutex);
  Lookup l = resolve(s, prefix, key);
  if (l.node) mark_used(s, l.full);
  lock.unlock();
  return f(l.node);
}

}  // namespace config_internal
}  // namespace cgda
