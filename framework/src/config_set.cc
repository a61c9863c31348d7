// Config::set(): --set KEY=VALUE.
#include "text.h"
#include "config_internal.h"


#include <fmt/format.h>
#include <toml++/toml.h>

#include "cgda/error.h"

namespace cgda {

using namespace config_internal;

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

}  // namespace cgda
