#include "text.h"
#include "cgda/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "cgda/error.h"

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

namespace {

// One step of a dotted path: a key, optionally followed by an array index
// ("features[1]" = element 1 of the array 'features').
struct Segment {
  std::string key;
  std::optional<std::size_t> index;
};

std::string join(const std::string& prefix, std::string_view key) {
  if (prefix.empty()) return std::string(key);
  if (key.empty()) return prefix;
  return prefix + "." + std::string(key);
}

// Splits "a.b[2].c" into segments; malformed paths yield nullopt.
std::optional<std::vector<Segment>> split_path(std::string_view path) {
  std::vector<Segment> out;
  if (path.empty()) return out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    std::string_view part = path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    Segment seg;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string_view::npos) {
      if (part.back() != ']') return std::nullopt;
      const std::string_view digits = part.substr(bracket + 1, part.size() - bracket - 2);
      if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return std::nullopt;
      seg.index = std::stoul(std::string(digits));
      part = part.substr(0, bracket);
    }
    if (part.empty()) return std::nullopt;
    seg.key = std::string(part);
    out.push_back(std::move(seg));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return out;
}

std::string describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return fmt::format("string \"{}\"", node.as_string()->get());
    case toml::node_type::integer:
      return fmt::format("integer {}", node.as_integer()->get());
    case toml::node_type::floating_point:
      return fmt::format("float {}", node.as_floating_point()->get());
    case toml::node_type::boolean:
      return fmt::format("boolean {}", node.as_boolean()->get() ? "true" : "false");
    case toml::node_type::array:
      return fmt::format("array of {} element{}", node.as_array()->size(), node.as_array()->size() == 1 ? "" : "s");
    case toml::node_type::table:
      return "table";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    default:
      return "nothing";
  }
}

std::string position(const std::string& source, const toml::source_region& region) {
  if (region.begin.line == 0) return source;
  // A node merged from an extended file names that file.
  const std::string& file = region.path ? *region.path : source;
  return fmt::format("{}:{}:{}", file, region.begin.line, region.begin.column);
}

// A table that names another plugin than the base's: its keys are that
// plugin's, and the base's would be unknown keys to it.
bool switches_plugin(const toml::table& base, const toml::table& child) {
  const auto* a = base.get_as<std::string>("plugin");
  const auto* b = child.get_as<std::string>("plugin");
  return a && b && a->get() != b->get();
}

// `extends`: the child's keys go over the base's. Tables merge key by key
// (unless the child's names another plugin: then it replaces the base's),
// arrays of tables are appended (a variant adds interventions or features),
// anything else is replaced.
void merge_into(toml::table& base, toml::table& child) {
  for (auto&& [key, node] : child) {
    toml::node* existing = base.get(key);
    if (existing && existing->is_table() && node.is_table() &&
        !switches_plugin(*existing->as_table(), *node.as_table())) {
      merge_into(*existing->as_table(), *node.as_table());
    } else if (existing && existing->is_array_of_tables() && node.is_array_of_tables()) {
      for (auto&& element : *node.as_array()) existing->as_array()->push_back(std::move(element));
    } else {
      base.insert_or_assign(key, std::move(node));
    }
  }
}


std::optional<std::string> closest(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = internal::edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(1, std::min(word.size(), best ? best->size() : 0) / 3);
  if (best && best_d > 0 && best_d <= limit) return best;
  return std::nullopt;
}

// Keys of a table in file order (keys created by --set, which have no
// position, come last in name order).
std::vector<std::pair<std::string, const toml::node*>> ordered(const toml::table& table) {
  std::vector<std::tuple<toml::source_index, toml::source_index, std::string, const toml::node*>> rows;
  for (auto&& [k, v] : table) {
    const auto& pos = k.source().begin;
    const toml::source_index line = pos.line == 0 ? std::numeric_limits<toml::source_index>::max() : pos.line;
    rows.emplace_back(line, pos.column, std::string(k.str()), &v);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a)) <
           std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b));
  });
  std::vector<std::pair<std::string, const toml::node*>> out;
  for (auto& r : rows) out.emplace_back(std::get<2>(r), std::get<3>(r));
  return out;
}

// Walks `prefix` from the root to the table it names (nullptr if gone).
toml::table* find_table(toml::table& root, const std::string& prefix) {
  auto segments = split_path(prefix);
  if (!segments) return nullptr;
  toml::node* cur = &root;
  for (const auto& seg : *segments) {
    auto* t = cur->as_table();
    if (!t) return nullptr;
    cur = t->get(seg.key);
    if (!cur) return nullptr;
    if (seg.index) {
      auto* a = cur->as_array();
      if (!a || *seg.index >= a->size()) return nullptr;
      cur = a->get(*seg.index);
    }
  }
  return cur->as_table();
}

// The parent prefix and last key of a dotted key relative to a view.
std::pair<std::string, std::string> split_last(const std::string& full) {
  const std::size_t dot = full.rfind('.');
  if (dot == std::string::npos) return {"", full};
  return {full.substr(0, dot), full.substr(dot + 1)};
}

}  // namespace

// ---------------------------------------------------------------------------

Config::Config() : state_(std::make_shared<State>()) {}
Config::~Config() = default;
Config::Config(const Config&) = default;
Config& Config::operator=(const Config&) = default;
Config::Config(std::shared_ptr<State> state, std::string prefix)
    : state_(std::move(state)), prefix_(std::move(prefix)) {}

Config Config::load(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw Error(fmt::format("{}: cannot read config file: no such file", name));
  if (std::filesystem::is_directory(file, ec))
    throw Error(fmt::format("{}: cannot read config file: it is a folder", name));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot read config file: permission denied or unreadable", name));
  std::stringstream text;
  text << in.rdbuf();
  Config c = parse(text.str(), name);
  c.state_->base_dir = std::filesystem::absolute(file, ec).parent_path();
  // extends = "paint.toml": this file is a variant of another one in the
  // same folder (so relative paths mean the same in both).
  if (const toml::node* ext = c.state_->root.get("extends")) {
    const std::string where = position(name, ext->source());
    if (!ext->is_string()) throw Error(fmt::format("{}: key 'extends': expected a file name (a string)", where));
    const std::filesystem::path base_name(ext->as_string()->get());
    if (base_name.has_parent_path() || base_name.empty())
      throw Error(fmt::format("{}: key 'extends': expected a file in the same folder, found '{}'", where,
                              base_name.string()));
    static thread_local int depth = 0;
    if (depth >= 8) throw Error(fmt::format("{}: key 'extends': more than 8 levels (a cycle?)", where));
    ++depth;
    Config base = [&] {
      try {
        return load(file.parent_path() / base_name);
      } catch (...) {
        --depth;
        throw;
      }
    }();
    --depth;
    c.state_->root.erase("extends");
    merge_into(base.state_->root, c.state_->root);
    c.state_->root = std::move(base.state_->root);
  }
  return c;
}

Config Config::parse(std::string_view toml_text, const std::string& source) {
  auto state = std::make_shared<State>();
  state->source = source;
  std::error_code ec;
  state->base_dir = std::filesystem::absolute(std::filesystem::path(source), ec).parent_path();
  try {
    state->root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}: TOML syntax error: {}", position(source, e.source()), e.description()));
  }
  return Config(std::move(state), "");
}

const std::string& Config::source() const { return state_->source; }
std::string Config::prefix() const { return prefix_; }

namespace {

// A key resolved relative to a view: the node (nullptr if absent) and the
// dotted path of the key and of its parent table.
struct Lookup {
  const toml::node* node = nullptr;
  std::string full;
  std::string parent;
  std::string leaf;
};

// What was asked of every Config in this process (Config::queries()): one
// row per source and key, array indexes folded to "[]", the keys of a table
// read as names (keys()) folded to "table.*". The first ask names the type;
// a later one may only add the default.
struct QueryLog {
  std::mutex mutex;
  std::vector<Config::KeyQuery> rows;
  std::map<std::pair<std::string, std::string>, std::size_t> index;  // (source, key) -> row
  std::set<std::pair<std::string, std::string>> name_tables;         // (source, table) read by keys()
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
                std::optional<std::string> def = std::nullopt) {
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

void note_name_table(const Config::State& s, const std::string& prefix) {
  QueryLog& log = query_log();
  std::lock_guard lock(log.mutex);
  log.name_tables.insert({s.source, fold_indexes(prefix)});
}

std::string quoted(const std::string& text) { return fmt::format("\"{}\"", text); }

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
  // The key itself or a table above it was given with --set.
  std::string path = full;
  while (true) {
    if (s.overrides.count(path)) return path;
    const std::size_t dot = path.rfind('.');
    if (dot == std::string::npos) return std::nullopt;
    path.resize(dot);
  }
}

}  // namespace

std::string Config::where(std::string_view key) const {
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  const std::string full = join(prefix_, key);
  if (auto o = override_of(s, full)) {
    if (*o == full) return fmt::format("--set {}", full);
    return fmt::format("--set {}: key '{}'", *o, full);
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
  return fmt::format("{}: {} '{}'", at, key.empty() ? "table" : "key", full);
}

void Config::fail(std::string_view key, const std::string& what) const {
  throw Error(fmt::format("{}: {}", where(key), what));
}

// ---------------------------------------------------------------------------

bool Config::has(std::string_view key) const {
  std::lock_guard lock(state_->mutex);
  return resolve(*state_, prefix_, key).node != nullptr;
}

std::vector<std::string> Config::keys() const {
  note_name_table(*state_, prefix_);
  std::lock_guard lock(state_->mutex);
  const toml::table* t = find_table(state_->root, prefix_);
  std::vector<std::string> out;
  if (!t) return out;
  for (auto& [k, v] : ordered(*t)) out.push_back(k);
  return out;
}

namespace {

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

}  // namespace

std::optional<Config> Config::optional_section(std::string_view key) const {
  note_query(*state_, prefix_, key, "table");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) -> std::optional<Config> {
    if (!n) return std::nullopt;
    if (!n->is_table()) fail(key, fmt::format("expected a table, found {}", describe(*n)));
    return Config(state_, join(prefix_, key));
  });
}

Config Config::section(std::string_view key) const {
  auto c = optional_section(key);
  if (!c) fail(key, "missing required table");
  return *c;
}

std::string Config::get_string(std::string_view key) const {
  note_query(*state_, prefix_, key, "string");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected a string)");
    if (!n->is_string()) fail(key, fmt::format("expected a string, found {}", describe(*n)));
    return n->as_string()->get();
  });
}

std::string Config::get_string(std::string_view key, const std::string& def) const {
  note_query(*state_, prefix_, key, "string", quoted(def));
  if (!has(key)) return def;
  return get_string(key);
}

namespace {

std::optional<double> as_number(const toml::node& n) {
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  if (n.is_floating_point()) return n.as_floating_point()->get();
  return std::nullopt;
}

}  // namespace

double Config::get_number(std::string_view key) const {
  note_query(*state_, prefix_, key, "number");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected a number)");
    auto v = as_number(*n);
    if (!v) fail(key, fmt::format("expected a number, found {}", describe(*n)));
    if (!std::isfinite(*v)) fail(key, fmt::format("expected a finite number, found {}", describe(*n)));
    return *v;
  });
}

double Config::get_number(std::string_view key, double def) const {
  note_query(*state_, prefix_, key, "number", fmt::format("{}", def));
  if (!has(key)) return def;
  return get_number(key);
}

double Config::get_number(std::string_view key, double def, double lo, double hi) const {
  note_query(*state_, prefix_, key, fmt::format("number in [{}, {}]", lo, hi), fmt::format("{}", def));
  const double v = get_number(key, def);
  if (!(v >= lo && v <= hi)) {
    if (has(key))
      fail(key, fmt::format("expected a number in [{}, {}], found {}", lo, hi, v));
    fail(key, fmt::format("default {} outside [{}, {}]", v, lo, hi));
  }
  return v;
}

std::int64_t Config::get_int(std::string_view key) const {
  note_query(*state_, prefix_, key, "integer");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected an integer)");
    if (!n->is_integer()) fail(key, fmt::format("expected an integer, found {}", describe(*n)));
    return n->as_integer()->get();
  });
}

std::int64_t Config::get_int(std::string_view key, std::int64_t def) const {
  note_query(*state_, prefix_, key, "integer", fmt::format("{}", def));
  if (!has(key)) return def;
  return get_int(key);
}

std::int64_t Config::get_int(std::string_view key, std::int64_t def, std::int64_t lo, std::int64_t hi) const {
  note_query(*state_, prefix_, key, fmt::format("integer in [{}, {}]", lo, hi), fmt::format("{}", def));
  const std::int64_t v = get_int(key, def);
  if (v < lo || v > hi) {
    if (has(key)) fail(key, fmt::format("expected an integer in [{}, {}], found {}", lo, hi, v));
    fail(key, fmt::format("default {} outside [{}, {}]", v, lo, hi));
  }
  return v;
}

bool Config::get_bool(std::string_view key) const {
  note_query(*state_, prefix_, key, "bool");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected true or false)");
    if (!n->is_boolean()) fail(key, fmt::format("expected true or false, found {}", describe(*n)));
    return n->as_boolean()->get();
  });
}

bool Config::get_bool(std::string_view key, bool def) const {
  note_query(*state_, prefix_, key, "bool", def ? "true" : "false");
  if (!has(key)) return def;
  return get_bool(key);
}

std::vector<double> Config::get_numbers(std::string_view key) const {
  note_query(*state_, prefix_, key, "numbers");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected an array of numbers)");
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of numbers, found {}", describe(*n)));
    std::vector<double> out;
    out.reserve(a->size());
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      auto v = as_number(e);
      const std::string elem = fmt::format("{}[{}]", key, i);
      if (!v) fail(elem, fmt::format("expected a number, found {}", describe(e)));
      if (!std::isfinite(*v)) fail(elem, fmt::format("expected a finite number, found {}", describe(e)));
      out.push_back(*v);
    }
    return out;
  });
}

std::vector<std::string> Config::get_strings(std::string_view key) const {
  note_query(*state_, prefix_, key, "strings");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected an array of strings)");
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of strings, found {}", describe(*n)));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      if (!e.is_string()) fail(fmt::format("{}[{}]", key, i), fmt::format("expected a string, found {}", describe(e)));
      out.push_back(e.as_string()->get());
    }
    return out;
  });
}

std::vector<Config> Config::get_tables(std::string_view key) const {
  note_query(*state_, prefix_, key, "tables");
  return with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected an array of tables)");
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of tables, found {}", describe(*n)));
    std::vector<Config> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string elem = fmt::format("{}[{}]", key, i);
      if (!e.is_table()) fail(elem, fmt::format("expected a table, found {}", describe(e)));
      out.push_back(Config(state_, join(prefix_, elem)));
    }
    return out;
  });
}

std::string Config::get_choice(std::string_view key, const std::string& def,
                               const std::vector<std::string>& choices) const {
  {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    // A default outside the choices makes the key required.
    const bool has_default = std::find(choices.begin(), choices.end(), def) != choices.end();
    note_query(*state_, prefix_, key, "one of " + list, has_default ? std::optional(quoted(def)) : std::nullopt);
  }
  // Not get_string(key, def): that would record `def` as the default.
  const std::string v = has(key) ? get_string(key) : def;
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "'" : ", '") + c + "'";
  std::string hint;
  if (auto near = closest(v, choices)) hint = fmt::format(" (did you mean '{}'?)", *near);
  fail(key, fmt::format("expected one of {}, found \"{}\"{}", list, v, hint));
}

std::filesystem::path Config::get_path(std::string_view key, bool must_exist) const {
  note_query(*state_, prefix_, key, "path");
  const std::string text = with_node(*state_, prefix_, key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected a path)");
    if (!n->is_string()) fail(key, fmt::format("expected a path (a string), found {}", describe(*n)));
    return n->as_string()->get();
  });
  if (text.empty()) fail(key, "expected a path, found an empty string");
  std::filesystem::path p(text);
  if (p.is_relative()) p = state_->base_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (must_exist && !std::filesystem::exists(p, ec)) fail(key, fmt::format("file not found: {}", p.string()));
  return p;
}

// ---------------------------------------------------------------------------

void Config::set(const std::string& dotted_key, const std::string& value) {
  const std::string full = join(prefix_, dotted_key);
  auto segments = split_path(dotted_key);
  if (!segments || segments->empty())
    throw Error(fmt::format("--set {}={}: expected KEY=VALUE with KEY like 'a.b.c', found key '{}'", dotted_key,
                            value, dotted_key));
  // VALUE as TOML; a bare word that is not TOML is a string (--set strategy.plugin=oet).
  toml::table parsed;
  bool is_toml = true;
  try {
    parsed = toml::parse("v = " + value, std::string_view("--set"));
  } catch (const toml::parse_error&) {
    is_toml = false;
  }
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  toml::table* table = find_table(s.root, prefix_);
  if (!table) throw Error(fmt::format("--set {}: the table '{}' no longer exists", full, prefix_));
  std::string path = prefix_;
  for (std::size_t i = 0; i + 1 < segments->size(); ++i) {
    const auto& seg = (*segments)[i];
    path = join(path, seg.key);
    toml::node* n = table->get(seg.key);
    if (!n) {
      if (seg.index) throw Error(fmt::format("--set {}: no array '{}' to index", full, path));
      table->insert_or_assign(seg.key, toml::table{});
      n = table->get(seg.key);
    }
    if (seg.index) {
      toml::array* a = n->as_array();
      if (!a || *seg.index >= a->size() || !a->get(*seg.index)->is_table())
        throw Error(fmt::format("--set {}: '{}' has no table element {} (found {})", full, path, *seg.index,
                                describe(*n)));
      n = a->get(*seg.index);
      path += fmt::format("[{}]", *seg.index);
    }
    table = n->as_table();
    if (!table)
      throw Error(fmt::format("--set {}: '{}' is {}, not a table", full, path, describe(*n)));
  }
  const auto& last = segments->back();
  if (last.index) throw Error(fmt::format("--set {}: cannot set one array element; set the whole array", full));
  if (is_toml && parsed.size() == 1 && parsed.get("v")) {
    parsed.get("v")->visit([&](auto&& node) { table->insert_or_assign(last.key, std::move(node)); });
  } else {
    table->insert_or_assign(last.key, value);
  }
  s.overrides.insert(full);
}

// ---------------------------------------------------------------------------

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
      if (auto near = closest(key, known)) msg += fmt::format(" (did you mean '{}'?)", *near);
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
  return log.rows;
}

}  // namespace cgda
