// Config: parsing a file or text, `extends`, and the TOML helpers the other parts share.
#include "text.h"
#include "config_internal.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>
#include <tuple>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "cgda/error.h"
#include "cgda/input_file.h"

namespace cgda {

// The deepest a config nests (docs/robustness.md): far beyond any config.
constexpr std::size_t kMaxTomlDepth = 64;

using namespace config_internal;

namespace {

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
      // The child's key replaces the base's too, so that a message about
      // the value points into the file that gave it.
      if (existing) base.erase(key);
      base.insert_or_assign(key, std::move(node));
    }
  }
}

}  // namespace

namespace config_internal {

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

std::string as_written(const toml::value<std::int64_t>& value) {
  const std::int64_t v = value.get();
  const auto flags = value.flags();
  // The magnitude as unsigned, so that the most negative value prints too.
  const std::uint64_t mag = v < 0 ? 0 - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  const char* sign = v < 0 ? "-" : "";
  if ((flags & toml::value_flags::format_as_hexadecimal) != toml::value_flags::none)
    return fmt::format("{}0x{:X}", sign, mag);
  if ((flags & toml::value_flags::format_as_octal) != toml::value_flags::none)
    return fmt::format("{}0o{:o}", sign, mag);
  if ((flags & toml::value_flags::format_as_binary) != toml::value_flags::none)
    return fmt::format("{}0b{:b}", sign, mag);
  return fmt::format("{}", v);
}

std::string describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return fmt::format("string \"{}\"", internal::excerpt(node.as_string()->get()));
    case toml::node_type::integer:
      return fmt::format("integer {}", as_written(*node.as_integer()));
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

}  // namespace config_internal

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
  // Regular files only, capped (cgda/input_file.h): a FIFO or /dev/zero
  // named as a config, or as the file it extends, is refused, not read.
  Config c = parse(read_input(file, "config file", kMaxConfigBytes), name);
  c.state_->base_dir = std::filesystem::absolute(file, ec).parent_path();
  // extends = "paint.toml": this file is a variant of another one in the
  // same folder (so relative paths mean the same in both).
  if (const toml::node* ext = c.state_->root.get("extends")) {
    const std::string where = position(name, ext->source());
    if (!ext->is_string()) throw Error(fmt::format("{}: key 'extends': expected a file name (a string)", where));
    const std::filesystem::path base_name(ext->as_string()->get());
    if (base_name.has_parent_path() || base_name.empty())
      throw Error(fmt::format("{}: key 'extends': expected a file in the same folder, found '{}'", where,
                              internal::excerpt(base_name.string())));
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
  // toml++ parses nesting by recursion: a key of 50 000 dotted parts
  // overflowed the call stack. Past kMaxTomlDepth, refused before it sees
  // the text.
  if (const auto deep = internal::toml_nesting_beyond(toml_text, kMaxTomlDepth)) {
    const auto line = 1 + std::count(toml_text.begin(), toml_text.begin() + static_cast<std::ptrdiff_t>(*deep), '\n');
    throw Error(fmt::format("{}:{}: TOML nested more than {} deep (a key of more than {} dotted parts, or arrays "
                            "and inline tables nested deeper)",
                            source, line, kMaxTomlDepth, kMaxTomlDepth));
  }
  try {
    state->root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}: TOML syntax error: {}", position(source, e.source()),
                            internal::excerpt(e.description(), 2 * internal::kExcerptBytes)));
  }
  return Config(std::move(state), "");
}

const std::string& Config::source() const { return state_->source; }
std::string Config::prefix() const { return prefix_; }

}  // namespace cgda
