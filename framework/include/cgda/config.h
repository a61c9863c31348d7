// Config: a view over one TOML table (toml++) that remembers which keys were
// read, so that a key nobody read is reported as unknown. Every error names
// the file, line, column and dotted key, what was expected and what was found.
#pragma once

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cgda {

class Config {
 public:
  // Parses a TOML file. Throws cgda::Error("FILE:LINE:COL: ...") on a syntax
  // error or a missing/unreadable file. A top-level `extends = "base.toml"`
  // (a file in the same folder) makes this file a variant of base.toml: its
  // tables merge over the base's key by key, its arrays of tables are
  // appended, other values replace the base's.
  static Config load(const std::filesystem::path& file);
  // Parses TOML text; `source` names it in messages (e.g. a file name).
  static Config parse(std::string_view toml, const std::string& source);

  // --set KEY=VALUE: VALUE is parsed as a TOML value (a bare word that is not
  // valid TOML is taken as a string). Creates intermediate tables as needed.
  void set(const std::string& dotted_key, const std::string& value);
  // Every --set of a command line, "KEY=VALUE" split at the first '=', in
  // order: the one --set parser of every tool. One without '=' or with an
  // empty KEY is a cgda::Error naming it.
  void apply_sets(const std::vector<std::string>& assignments);
  // Whether `key` (relative to this table), or a table above it, was given
  // with --set.
  bool from_set(std::string_view key) const;
  // Removes a present `key` of this table from the document every view of
  // it shares (the host's resolution of a --set that overrides a plugin's
  // sub-table, plugin_table()); an absent key is no error.
  void remove(std::string_view key);

  bool has(std::string_view key) const;
  Config section(std::string_view key) const;  // required table
  std::optional<Config> optional_section(std::string_view key) const;
  std::vector<std::string> keys() const;       // keys of this table, in file order

  // This table merged with its sub-table `sub` (how a plugin sees
  // [strategy] + [strategy.oet]): a key the sub-table holds is read from
  // there, and errors point there; any other key from this table.
  Config merged_with(std::string_view sub) const;
  // Marks a present key and everything below it as read, for what the host
  // checked itself and no plugin reads (another plugin's sub-table, a key
  // its sub-table overrides).
  void mark_read(std::string_view key) const;
  // The keys present in this table (or in its sub-table `table`, dotted), in
  // file order, neither read nor noted as asked: for checking a table
  // against a plugin's declarations.
  std::vector<std::string> present_keys(std::string_view table = {}) const;
  // Whether `key` is present and holds a table (not read).
  bool holds_table(std::string_view key) const;

  // Required values; wrong type or missing key -> cgda::Error.
  std::string get_string(std::string_view key) const;
  double get_number(std::string_view key) const;  // integer or float
  std::int64_t get_int(std::string_view key) const;
  bool get_bool(std::string_view key) const;
  std::vector<double> get_numbers(std::string_view key) const;
  std::vector<std::string> get_strings(std::string_view key) const;
  std::vector<Config> get_tables(std::string_view key) const;  // array of tables

  // Optional values with defaults (the key is still type-checked if present).
  std::string get_string(std::string_view key, const std::string& def) const;
  double get_number(std::string_view key, double def) const;
  std::int64_t get_int(std::string_view key, std::int64_t def) const;
  bool get_bool(std::string_view key, bool def) const;

  // Range-checked numbers: out of [lo, hi] -> cgda::Error naming the range.
  double get_number(std::string_view key, double def, double lo, double hi) const;
  std::int64_t get_int(std::string_view key, std::int64_t def, std::int64_t lo,
                       std::int64_t hi) const;
  // An integer for a narrower type T (int, std::size_t, ...): range-checked
  // in 64 bits against [lo, hi] (by default T's whole range) before it is
  // narrowed, so that 4294967306 for an int is an error naming the range
  // and the value as written, never 10. Read every integer a plugin keeps
  // in anything but std::int64_t through this (or the ranged get_int).
  template <std::integral T>
  T get_int_as(std::string_view key, T def, T lo = std::numeric_limits<T>::min(),
               T hi = std::numeric_limits<T>::max()) const {
    static_assert(sizeof(T) < sizeof(std::int64_t) || std::is_signed_v<T>,
                  "a 64-bit unsigned key: read it with get_int and a range within int64");
    return static_cast<T>(get_int(key, static_cast<std::int64_t>(def), static_cast<std::int64_t>(lo),
                                  static_cast<std::int64_t>(hi)));
  }
  // One of a fixed set of strings.
  std::string get_choice(std::string_view key, const std::string& def,
                         const std::vector<std::string>& choices) const;
  // A path, relative paths resolved against the config file's folder; with
  // must_exist, a missing file is an error naming the key.
  std::filesystem::path get_path(std::string_view key, bool must_exist = true) const;

  // "FILE:LINE:COL: key 'a.b.c'" (or the table's position when key is empty).
  std::string where(std::string_view key = {}) const;
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;

  // Throws for the first key under this table (recursively) that was never
  // read, listing the keys that were read at the same level.
  void check_all_used() const;

  const std::string& source() const;  // file name or source label
  std::string prefix() const;         // dotted path of this table ("" for root)

  // One key somebody asked for, present or not: what the config reference
  // (docs/config.md) must list, so that it is tested against the code
  // (cgda-host --check --list-keys).
  struct KeyQuery {
    std::string source;  // the config's file name (or source label)
    // Dotted, array indexes as "[]" ("features[].plugin"); a table whose keys
    // are names (read through keys()) has one entry "table.*".
    std::string key;
    // "string", "number", "integer", "bool", "numbers", "strings", "path",
    // "table", "tables", with a range ("integer in [1, 100]") or a choice
    // ("one of independent, multivariate").
    std::string type;
    std::optional<std::string> default_value;  // TOML text; none when required or optional without one
    // False when the key has a default or the code asked has() before reading
    // it (an optional key: the code works without it).
    bool required = true;
  };
  // Every key asked of any Config in this process, in the order first asked.
  static std::vector<KeyQuery> queries();

  Config();  // an empty root table
  ~Config();
  Config(const Config&);
  Config& operator=(const Config&);

  struct State;  // implementation detail (toml++ document + used-key set)

 private:
  Config(std::shared_ptr<State> state, std::string prefix);
  // The dotted prefix `key` is read under: the sub-table of a merged view
  // when it holds the key's first segment, else this table.
  std::string scope(std::string_view key) const;
  std::shared_ptr<State> state_;
  std::string prefix_;
  std::string overlay_;  // merged_with(): the sub-table's dotted path
};

}  // namespace cgda
