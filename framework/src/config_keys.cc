// Config: which keys were asked for and read, where a key is (for messages), and the unread-key check.
#include "text.h"
#include "config_internal.h"

#include <algorithm>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "cgda/error.h"

namespace cgda {

using namespace config_internal;

namespace config_internal {

// What was asked of every Config in this process (Config::queries()): one
// row per source and key, array indexes folded to "[]", the keys of a table
// read as names (keys()) folded to "table.*". The first ask names the type;
// a later one may only add the default.
struct QueryLog {
  std::mutex mutex;
  std::vector<Config::KeyQuery> rows;
  std::map<std::pair<std::string, std::string>, std::size_t> index;  // (source, key) -> row
  std::set<std::pair<std::string, std::string>> name_tables;         // (source, table) read by keys()
  std::set<std::pair<std::string, std::string>> probed;              // (source, key) asked by has()
};

QueryLog& query_log() {
  static QueryLog log;
  return log;
}

// "features[2].plugin" -> "features[].plugin".
std::string fold_indexes(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

void note_query(const Config::State& s, const std::string& prefix, std::string_view key, std::string type,
                std::optional<std::string> def) {
  std::string full = fold_indexes(join(prefix, key));
  QueryLog& log = query_log();
  std::lock_guard lock(log.mutex);
  const auto [parent, leaf] = split_last(full);
  if (!parent.empty() && log.name_tables.count({s.source, parent})) full = parent + ".*";
  auto [it, added] = log.index.try_emplace({s.source, full}, log.rows.size());
  if (added) {
    log.rows.push_back({s.source, full, std::move(type), std::move(def)});
    return;
  }
  auto& row = log.rows[it->second];
  if (!row.default_value && def) row.default_value = std::move(def);
}

void note_probe(const Config::State& s, const std::string& prefix, std::string_view key) {
  std::string full = fold_indexes(join(prefix, key));
  QueryLog& log = query_log();
  std::lock_guard lock(log.mutex);
  const auto [parent, leaf] = split_last(full);
  if (!parent.empty() && log.name_tables.count({s.source, parent})) full = parent + ".*";
  log.probed.insert({s.source, full});
}

void note_name_table(const Config::State& s, const std::string& prefix) {
  QueryLog& log = query_log();
  std::lock_guard lock(log.mutex);
  log.name_tables.insert({s.source, fold_indexes(prefix)});
}

std::string quoted(const std::string& text) { return fmt::format("\"{}\"", internal::excerpt(text)); }

// Resolution of `key` (which may itself be dotted) below this view. Records
// the key as known at its level; does not mark it used.
Lookup resolve(Config::State& s, const std::string& prefix, std::string_view key) {
  Lookup out;
  out.full = join(prefix, key);
  auto [parent, leaf] = split_last(out.full);
  out.parent = parent;
  out.leaf = leaf;
  {
    auto& names = s.known[parent];
    if (std::find(names.begin(), names.end(), leaf) == names.end()) names.push_back(leaf);
  }
  const toml::table* table = find_table(s.root, prefix);
  if (!table) return out;
  auto segments = split_path(std::string(key));
  if (!segments || segments->empty()) return out;
  for (std::size_t i = 0; i + 1 < segments->size(); ++i) {
    const toml::node* n = table->get((*segments)[i].key);
    if (!n || (*segments)[i].index) return out;
    table = n->as_table();
    if (!table) return out;
  }
  if (segments->back().index) return out;
  out.node = table->get(segments->back().key);
  return out;
}

void mark_used(Config::State& s, const std::string& full) {
  // A dotted read also uses the tables on its way.
  std::string path;
  auto segments = split_path(full);
  if (!segments) return;
  for (const auto& seg : *segments) {
    path = join(path, seg.key);
    s.used.insert(path);
    if (seg.index) path += fmt::format("[{}]", *seg.index);
  }
}

std::optional<std::string> override_of(const Config::State& s, const std::string& full) {
  // The key itself or a table or array above it was given with --set
  // ("action.scales" for "action.scales[0]").
  std::string path = full;
  while (true) {
    if (s.overrides.count(path)) return path;
    const std::size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos) return std::nullopt;
    path.resize(cut);
  }
}

}  // namespace config_internal

std::string Config::where(std::string_view key) const {
  const std::string full = join(scope(key), key);
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  if (auto o = override_of(s, full)) {
    if (*o == full) return fmt::format("--set {}", internal::excerpt(full));
    return fmt::format("--set {}: key '{}'", internal::excerpt(*o), internal::excerpt(full));
  }
  // Point at the key itself if present, else at the deepest table on its way.
  std::string at = s.source;
  auto segments = split_path(full);
  if (segments) {
    const toml::node* cur = &s.root;
    for (const auto& seg : *segments) {
      const toml::table* t = cur->as_table();
      if (!t) break;
      auto it = t->find(seg.key);
      if (it == t->end()) break;
      cur = &it->second;
      // A [table] header: its line start; a key = value: the key.
      at = position(s.source, cur->is_table() && cur->source().begin.line ? cur->source() : it->first.source());
      if (seg.index) {
        const toml::array* a = cur->as_array();
        if (!a || *seg.index >= a->size()) break;
        cur = a->get(*seg.index);
        at = position(s.source, cur->source());
      }
    }
  }
  if (full.empty()) return at;
  return fmt::format("{}: {} '{}'", at, key.empty() ? "table" : "key", internal::excerpt(full));
}

void Config::fail(std::string_view key, const std::string& what) const {
  throw Error(fmt::format("{}: {}", where(key), what));
}

namespace {

// Marks every key below `node` (at dotted path `full`) as read.
void mark_subtree(Config::State& s, const toml::node& node, const std::string& full) {
  if (const toml::table* t = node.as_table()) {
    for (auto&& [k, v] : *t) {
      const std::string path = join(full, k.str());
      s.used.insert(path);
      mark_subtree(s, v, path);
    }
  } else if (const toml::array* a = node.as_array(); a && a->is_array_of_tables()) {
    for (std::size_t i = 0; i < a->size(); ++i) mark_subtree(s, *a->get(i), fmt::format("{}[{}]", full, i));
  }
}

}  // namespace

std::vector<std::string> Config::present_keys(std::string_view table) const {
  std::lock_guard lock(state_->mutex);
  std::vector<std::string> out;
  if (const toml::table* t = find_table(state_->root, join(prefix_, table)))
    for (auto& [k, v] : ordered(*t)) out.push_back(k);
  return out;
}

bool Config::holds_table(std::string_view key) const {
  std::lock_guard lock(state_->mutex);
  const toml::table* t = find_table(state_->root, join(prefix_, key));
  return t != nullptr;
}

void Config::mark_read(std::string_view key) const {
  std::lock_guard lock(state_->mutex);
  const Lookup l = resolve(*state_, prefix_, key);
  if (!l.node) return;
  mark_used(*state_, l.full);
  mark_subtree(*state_, *l.node, l.full);
}

namespace {

// The first present key below `table` nobody read: its dotted path and why.
std::optional<std::pair<std::string, std::string>> first_unused(const Config::State& s, const toml::table& table,
                                                                const std::string& prefix) {
  for (auto& [key, node] : ordered(table)) {
    const std::string full = join(prefix, key);
    if (!s.used.count(full)) {
      std::vector<std::string> known;
      if (auto it = s.known.find(prefix); it != s.known.end()) known = it->second;
      std::string msg = "unknown key";
      if (auto near = internal::closest(key, known)) msg += fmt::format(" (did you mean '{}'?)", *near);
      const std::string level = prefix.empty() ? "at the top level" : fmt::format("in '{}'", prefix);
      if (known.empty()) {
        msg += fmt::format("; nothing reads keys {}", level);
      } else {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        msg += fmt::format("; keys known {}: {}", level, list);
      }
      return std::make_pair(full, msg);
    }
    if (const toml::table* t = node->as_table()) {
      if (auto bad = first_unused(s, *t, full)) return bad;
    } else if (const toml::array* a = node->as_array(); a && a->is_array_of_tables()) {
      for (std::size_t i = 0; i < a->size(); ++i)
        if (auto bad = first_unused(s, *a->get(i)->as_table(), fmt::format("{}[{}]", full, i))) return bad;
    }
  }
  return std::nullopt;
}

}  // namespace

void Config::check_all_used() const {
  std::optional<std::pair<std::string, std::string>> bad;
  {
    std::lock_guard lock(state_->mutex);
    const toml::table* t = find_table(state_->root, prefix_);
    if (!t) return;
    bad = first_unused(*state_, *t, prefix_);
  }
  if (!bad) return;
  // where() wants a key relative to this view.
  const std::string rel = prefix_.empty() ? bad->first : bad->first.substr(prefix_.size() + 1);
  throw Error(fmt::format("{}: {}", where(rel), bad->second));
}

std::vector<Config::KeyQuery> Config::queries() {
  QueryLog& log = query_log();
  std::lock_guard lock(log.mutex);
  std::vector<Config::KeyQuery> rows = log.rows;
  for (auto& row : rows) row.required = !row.default_value && !log.probed.count({row.source, row.key});
  return rows;
}

}  // namespace cgda
