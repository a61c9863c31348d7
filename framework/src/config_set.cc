// Config::set(): --set KEY=VALUE.
#include "text.h"
#include "config_internal.h"


#include <algorithm>
#include <cctype>
#include <cstdint>
#include <limits>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "cgda/error.h"

namespace cgda {

using namespace config_internal;

namespace {

// "123", "-4_000", "0x1F": what TOML would read as an integer if it fitted.
bool looks_like_integer(std::string_view v) {
  if (!v.empty() && (v.front() == '+' || v.front() == '-')) v.remove_prefix(1);
  if (v.size() > 2 && v[0] == '0' && (v[1] == 'x' || v[1] == 'o' || v[1] == 'b')) {
    v.remove_prefix(2);
    return !v.empty() && std::all_of(v.begin(), v.end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) || c == '_'; });
  }
  return !v.empty() && std::all_of(v.begin(), v.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '_'; });
}

}  // namespace

void Config::apply_sets(const std::vector<std::string>& assignments) {
  for (const auto& assignment : assignments) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(fmt::format("--set {}: expected KEY=VALUE (e.g. --set optimizer.population=20), found no '='",
                              internal::excerpt(assignment)));
    set(assignment.substr(0, eq), assignment.substr(eq + 1));
  }
}

void Config::set(const std::string& dotted_key, const std::string& value) {
  const std::string full = join(prefix_, dotted_key);
  auto segments = split_path(dotted_key);
  if (!segments || segments->empty())
    throw Error(fmt::format("--set {}={}: expected KEY=VALUE with KEY like 'a.b.c', found key '{}'",
                            internal::excerpt(dotted_key), internal::excerpt(value), internal::excerpt(dotted_key)));
  // VALUE as TOML; a bare word that is not TOML is a string (--set strategy.plugin=oet).
  toml::table parsed;
  bool is_toml = true;
  // As in Config::parse: nesting toml++ would recurse into is refused first.
  if (internal::toml_nesting_beyond("v = " + value, 64))
    throw Error(fmt::format("--set {}: the value is nested more than 64 deep (arrays or inline tables)",
                            internal::excerpt(full)));
  try {
    parsed = toml::parse("v = " + value, std::string_view("--set"));
  } catch (const toml::parse_error&) {
    is_toml = false;
    // A number TOML cannot hold is no string: it is out of range.
    if (looks_like_integer(value))
      throw Error(fmt::format("--set {}: expected an integer in the 64-bit range [{}, {}], found {}",
                              internal::excerpt(full), std::numeric_limits<std::int64_t>::min(),
                              std::numeric_limits<std::int64_t>::max(), internal::excerpt(value)));
  }
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  toml::table* table = find_table(s.root, prefix_);
  if (!table) throw Error(fmt::format("--set {}: the table '{}' no longer exists", internal::excerpt(full), prefix_));
  std::string path = prefix_;
  for (std::size_t i = 0; i + 1 < segments->size(); ++i) {
    const auto& seg = (*segments)[i];
    path = join(path, seg.key);
    toml::node* n = table->get(seg.key);
    if (!n) {
      if (seg.index) throw Error(fmt::format("--set {}: no array '{}' to index", internal::excerpt(full), path));
      table->insert_or_assign(seg.key, toml::table{});
      n = table->get(seg.key);
    }
    if (seg.index) {
      toml::array* a = n->as_array();
      if (!a || *seg.index >= a->size() || !a->get(*seg.index)->is_table())
        throw Error(fmt::format("--set {}: '{}' has no table element {} (found {})", internal::excerpt(full), path, *seg.index,
                                describe(*n)));
      n = a->get(*seg.index);
      path += fmt::format("[{}]", *seg.index);
    }
    table = n->as_table();
    if (!table)
      throw Error(fmt::format("--set {}: '{}' is {}, not a table", internal::excerpt(full), path, describe(*n)));
  }
  const auto& last = segments->back();
  if (last.index) throw Error(fmt::format("--set {}: cannot set one array element; set the whole array", internal::excerpt(full)));
  if (is_toml && parsed.size() == 1 && parsed.get("v")) {
    parsed.get("v")->visit([&](auto&& node) { table->insert_or_assign(last.key, std::move(node)); });
  } else {
    table->insert_or_assign(last.key, value);
  }
  s.overrides.insert(full);
}

bool Config::from_set(std::string_view key) const {
  const State& s = *state_;
  std::lock_guard lock(state_->mutex);
  return override_of(s, join(prefix_, key)).has_value();
}

void Config::remove(std::string_view key) {
  auto segments = split_path(key);
  if (!segments || segments->empty() || segments->back().index)
    throw Error(fmt::format("Config::remove: expected a key like 'a.b', found '{}'", internal::excerpt(key)));
  std::string parent = prefix_;
  for (std::size_t i = 0; i + 1 < segments->size(); ++i) {
    if ((*segments)[i].index)
      throw Error(fmt::format("Config::remove: '{}' indexes an array", internal::excerpt(key)));
    parent = join(parent, (*segments)[i].key);
  }
  std::lock_guard lock(state_->mutex);
  if (toml::table* table = find_table(state_->root, parent)) table->erase(segments->back().key);
}

}  // namespace cgda
