// Config: the typed getters, and the views a table gives (sections, merged sub-tables).
#include "text.h"
#include "config_internal.h"

#include <algorithm>
#include <cmath>

#include <boost/dll/runtime_symbol_info.hpp>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "cgda/error.h"

namespace cgda {

using namespace config_internal;

bool Config::has(std::string_view key) const {
  const std::string at = scope(key);
  note_probe(*state_, at, key);
  std::lock_guard lock(state_->mutex);
  return resolve(*state_, at, key).node != nullptr;
}

std::vector<std::string> Config::keys() const {
  note_name_table(*state_, prefix_);
  std::lock_guard lock(state_->mutex);
  std::vector<std::string> out;
  // A merged view: the sub-table's keys, then the table's others (not the
  // sub-table itself).
  if (!overlay_.empty())
    if (const toml::table* sub = find_table(state_->root, overlay_))
      for (auto& [k, v] : ordered(*sub)) out.push_back(k);
  const toml::table* t = find_table(state_->root, prefix_);
  if (!t) return out;
  const std::string sub_name = overlay_.empty() ? std::string() : split_last(overlay_).second;
  for (auto& [k, v] : ordered(*t))
    if (k != sub_name && std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  return out;
}

std::string Config::scope(std::string_view key) const {
  if (overlay_.empty() || key.empty()) return prefix_;
  auto segments = split_path(key);
  if (!segments || segments->empty()) return prefix_;
  std::lock_guard lock(state_->mutex);
  const toml::table* sub = find_table(state_->root, overlay_);
  return sub && sub->get(segments->front().key) ? overlay_ : prefix_;
}

Config Config::merged_with(std::string_view sub) const {
  Config out(state_, prefix_);
  out.overlay_ = join(prefix_, sub);
  return out;
}


std::optional<Config> Config::optional_section(std::string_view key) const {
  note_query(*state_, scope(key), key, "table");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) -> std::optional<Config> {
    if (!n) return std::nullopt;
    if (!n->is_table()) fail(key, fmt::format("expected a table, found {}", describe(*n)));
    return Config(state_, join(scope(key), key));
  });
}

Config Config::section(std::string_view key) const {
  auto c = optional_section(key);
  if (!c) fail(key, "missing required table");
  return *c;
}

std::string Config::get_string(std::string_view key) const {
  note_query(*state_, scope(key), key, "string");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected a string)");
    if (!n->is_string()) fail(key, fmt::format("expected a string, found {}", describe(*n)));
    return n->as_string()->get();
  });
}

std::string Config::get_string(std::string_view key, const std::string& def) const {
  note_query(*state_, scope(key), key, "string", quoted(def));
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
  note_query(*state_, scope(key), key, "number");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected a number)");
    auto v = as_number(*n);
    if (!v) fail(key, fmt::format("expected a number, found {}", describe(*n)));
    if (!std::isfinite(*v)) fail(key, fmt::format("expected a finite number, found {}", describe(*n)));
    return *v;
  });
}

double Config::get_number(std::string_view key, double def) const {
  note_query(*state_, scope(key), key, "number", fmt::format("{}", def));
  if (!has(key)) return def;
  return get_number(key);
}

double Config::get_number(std::string_view key, double def, double lo, double hi) const {
  note_query(*state_, scope(key), key, fmt::format("number in [{}, {}]", lo, hi), fmt::format("{}", def));
  const double v = get_number(key, def);
  if (!(v >= lo && v <= hi)) {
    if (has(key))
      fail(key, fmt::format("expected a number in [{}, {}], found {}", lo, hi, v));
    fail(key, fmt::format("default {} outside [{}, {}]", v, lo, hi));
  }
  return v;
}

std::int64_t Config::get_int(std::string_view key) const {
  note_query(*state_, scope(key), key, "integer");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected an integer)");
    if (!n->is_integer()) fail(key, fmt::format("expected an integer, found {}", describe(*n)));
    return n->as_integer()->get();
  });
}

std::int64_t Config::get_int(std::string_view key, std::int64_t def) const {
  note_query(*state_, scope(key), key, "integer", fmt::format("{}", def));
  if (!has(key)) return def;
  return get_int(key);
}

std::int64_t Config::get_int(std::string_view key, std::int64_t def, std::int64_t lo, std::int64_t hi) const {
  note_query(*state_, scope(key), key, fmt::format("integer in [{}, {}]", lo, hi), fmt::format("{}", def));
  // Checked here, in 64 bits, before any caller narrows it: 4294967306 for
  // an int is refused, not read as 10. The message quotes the value as the
  // config wrote it (0x10 stays 0x10).
  if (!has(key)) {
    if (def < lo || def > hi) fail(key, fmt::format("default {} outside [{}, {}]", def, lo, hi));
    return def;
  }
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
    if (!n->is_integer()) fail(key, fmt::format("expected an integer in [{}, {}], found {}", lo, hi, describe(*n)));
    const std::int64_t v = n->as_integer()->get();
    if (v < lo || v > hi)
      fail(key, fmt::format("expected an integer in [{}, {}], found {}", lo, hi, as_written(*n->as_integer())));
    return v;
  });
}

bool Config::get_bool(std::string_view key) const {
  note_query(*state_, scope(key), key, "bool");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected true or false)");
    if (!n->is_boolean()) fail(key, fmt::format("expected true or false, found {}", describe(*n)));
    return n->as_boolean()->get();
  });
}

bool Config::get_bool(std::string_view key, bool def) const {
  note_query(*state_, scope(key), key, "bool", def ? "true" : "false");
  if (!has(key)) return def;
  return get_bool(key);
}

std::vector<double> Config::get_numbers(std::string_view key) const {
  note_query(*state_, scope(key), key, "numbers");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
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
  note_query(*state_, scope(key), key, "strings");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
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
  note_query(*state_, scope(key), key, "tables");
  return with_node(*state_, scope(key), key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected an array of tables)");
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of tables, found {}", describe(*n)));
    std::vector<Config> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string elem = fmt::format("{}[{}]", key, i);
      if (!e.is_table()) fail(elem, fmt::format("expected a table, found {}", describe(e)));
      out.push_back(Config(state_, join(scope(key), elem)));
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
    note_query(*state_, scope(key), key, "one of " + list, has_default ? std::optional(quoted(def)) : std::nullopt);
  }
  // Not get_string(key, def): that would record `def` as the default.
  const std::string v = has(key) ? get_string(key) : def;
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "'" : ", '") + c + "'";
  std::string hint;
  if (auto near = internal::closest(v, choices)) hint = fmt::format(" (did you mean '{}'?)", *near);
  fail(key, fmt::format("expected one of {}, found \"{}\"{}", list, internal::excerpt(v), hint));
}

namespace {

// The configs cgda ships (TEO's model, the reference worlds), for a path
// written "cgda:teo/teo.urdf": <prefix>/share/cgda/configs beside the
// libcgda that runs (an install, moved or not, whoever's program loaded
// it), else the source tree's configs/ (a build tree's libcgda), so that a
// config copied anywhere still names them (docs/config.md).
std::filesystem::path shipped_configs() {
  try {
    const std::filesystem::path library = boost::dll::this_line_location().string();
    const std::filesystem::path installed = library.parent_path().parent_path() / "share" / "cgda" / "configs";
    std::error_code ec;
    if (std::filesystem::is_directory(installed, ec)) return installed;
  } catch (const std::exception&) {
    // No library location (unusual platforms): the source tree's, below.
  }
  return CGDA_SOURCE_CONFIG_DIR;
}

constexpr std::string_view kShipped = "cgda:";

}  // namespace

std::filesystem::path Config::get_path(std::string_view key, bool must_exist) const {
  note_query(*state_, scope(key), key, "path");
  const std::string text = with_node(*state_, scope(key), key, [&](const toml::node* n) {
    if (!n) fail(key, "missing required key (expected a path)");
    if (!n->is_string()) fail(key, fmt::format("expected a path (a string), found {}", describe(*n)));
    return n->as_string()->get();
  });
  if (text.empty()) fail(key, "expected a path, found an empty string");
  std::filesystem::path p(text);
  if (text.starts_with(kShipped)) {
    p = std::filesystem::path(text.substr(kShipped.size()));
    if (p.empty() || p.is_absolute())
      fail(key, fmt::format("expected a path inside cgda's shipped configs after 'cgda:' (e.g. cgda:teo/teo.urdf), "
                            "found '{}'",
                            text));
    p = shipped_configs() / p;
  }
  if (p.is_relative()) p = state_->base_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (must_exist && !std::filesystem::exists(p, ec)) fail(key, fmt::format("file not found: {}", p.string()));
  return p;
}

}  // namespace cgda
