// A plugin's keys, declared once. A plugin keeps its options in one struct
// whose visit(Keys&) names every key beside the member that holds it, with
// its meaning, range and unit; the member's initial value is the default:
//
//   struct OetOptions {
//     int otc = 30;
//     std::optional<double> max_move_deg;
//     void visit(cgda::Keys& k) {
//       k("otc", otc, "most motor executions", {.min = 1, .max = 1000000});
//       k("max_move_deg", max_move_deg, "each step searches only genes within this",
//         {.above = 0, .unit = "deg", .absent = "the whole gene range"});
//     }
//   };
//
// Types: bool, int, std::int64_t, double, std::string, std::optional of
// int, double and strings, strings, numbers (std::vector<double>) and
// paths (std::filesystem::path). The one visit serves three ends, so the default, the range and the text
// cannot drift apart: read_keys<T>(config) reads and checks every key (its
// type, its range; errors name the file, line and key), declared_keys<T>()
// gives the KeySpec list of describe() (`cgda-host --describe`,
// docs/config.md), and check_keys(value, who) checks a struct made in code
// against the same ranges.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgda/config.h"

namespace cgda {

// One config key a plugin reads, as the plugin declares it (PluginDescription):
// the host checks configs against these, `cgda-host --describe` prints them
// and docs/config.md is tested against them.
struct KeySpec {
  std::string name;           // under the plugin's table; nested tables dotted ("wall.rows")
  std::string type;           // string, number, integer, bool, numbers, strings, path, table, tables
  std::string default_value;  // TOML text; empty when required or when there is no default
  std::string unit;           // "m", "deg", "N", "s", ... or empty
  std::string doc;            // one line
  bool required = false;
};

// What a declared key says beside its name and meaning (all optional).
struct KeyInfo {
  // Each with an initializer, so that {.min = 1} leaves the others empty
  // without a missing-initializer warning.
  std::optional<double> min = {};         // the smallest value taken
  std::optional<double> max = {};         // the largest value taken
  std::optional<double> above = {};       // values must be greater than this
  std::string_view unit = {};             // "deg", "m", "N", "s", ...
  std::string_view absent = {};           // a std::optional member: what no value means
  std::vector<std::string> choices = {};  // a string (or each of strings): one of these
  std::optional<std::size_t> count = {};  // numbers or strings: exactly this many
  bool required = false;                  // no default: the key must be given
  bool must_exist = true;                 // a path: the file or folder must exist
};

class Keys {
 public:
  explicit Keys(const Config& config);         // reads the members from config
  explicit Keys(std::vector<KeySpec>& out);    // declares the keys into out
  explicit Keys(std::string_view who);         // checks the members' values

  void operator()(std::string_view name, bool& value, std::string_view doc, const KeyInfo& info = {});
  void operator()(std::string_view name, int& value, std::string_view doc, const KeyInfo& info = {});
  void operator()(std::string_view name, std::int64_t& value, std::string_view doc, const KeyInfo& info = {});
  void operator()(std::string_view name, double& value, std::string_view doc, const KeyInfo& info = {});
  void operator()(std::string_view name, std::string& value, std::string_view doc, const KeyInfo& info = {});
  void operator()(std::string_view name, std::optional<int>& value, std::string_view doc,
                  const KeyInfo& info = {});
  void operator()(std::string_view name, std::optional<double>& value, std::string_view doc,
                  const KeyInfo& info = {});
  void operator()(std::string_view name, std::optional<std::vector<std::string>>& value, std::string_view doc,
                  const KeyInfo& info = {});
  void operator()(std::string_view name, std::vector<std::string>& value, std::string_view doc,
                  const KeyInfo& info = {});
  void operator()(std::string_view name, std::vector<double>& value, std::string_view doc, const KeyInfo& info = {});
  // Relative to the config file's folder (Config::get_path); an empty
  // member and not `required`: the key may be left out.
  void operator()(std::string_view name, std::filesystem::path& value, std::string_view doc,
                  const KeyInfo& info = {});

  // The config being read; nullptr while declaring or checking.
  const Config* config() const { return config_; }

 private:
  enum class Mode { read, declare, check };
  void declare(std::string_view name, std::string type, std::string default_value, std::string_view doc,
               const KeyInfo& info);
  void check_number(std::string_view name, double value, const KeyInfo& info, bool integer) const;

  Mode mode_;
  const Config* config_ = nullptr;
  std::vector<KeySpec>* out_ = nullptr;
  std::string who_;
};

template <class T>
T read_keys(const Config& config) {
  T value{};
  Keys keys(config);
  value.visit(keys);
  return value;
}

template <class T>
std::vector<KeySpec> declared_keys() {
  T value{};
  std::vector<KeySpec> out;
  Keys keys(out);
  value.visit(keys);
  return out;
}

// Throws cgda::Error("WHO: key 'NAME': ...") for the first member outside
// its declared range or choices.
template <class T>
void check_keys(T value, std::string_view who) {
  Keys keys(who);
  value.visit(keys);
}

}  // namespace cgda
