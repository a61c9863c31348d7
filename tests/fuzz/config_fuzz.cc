// Fuzz target: the config loader (framework/src/config_*.cc). One input is
// up to three parts separated by a line "%%": main.toml, base.toml (which
// main.toml may name in `extends`), and --set lines KEY=VALUE applied as
// cgda-host applies them. Every key is then read with every getter.
#include <cstdint>
#include <string>

#include "cgda/config.h"
#include "cgda/error.h"
#include "fuzz_support.h"

namespace {

using cgda::Config;

template <class F>
void attempt(F&& f) {
  try {
    f();
  } catch (const cgda::Error&) {
  }
}

// Reads every key of `c` as each type, descending into tables (and, at the
// top, into each table merged with its own sub-tables, as plugins see them:
// once, since a merged view holds its parent's keys again).
void walk(const Config& c, int depth, bool merge = true) {
  if (depth > 6) return;
  attempt([&] { c.present_keys(); });
  for (const std::string& key : c.keys()) {
    attempt([&] { c.where(key); });
    if (c.holds_table(key)) {
      attempt([&] { walk(c.section(key), depth + 1, merge); });
      if (merge) attempt([&] { walk(c.merged_with(key), depth + 1, false); });
      continue;
    }
    attempt([&] { c.get_string(key); });
    attempt([&] { c.get_number(key); });
    attempt([&] { c.get_int(key); });
    attempt([&] { c.get_int(key, 0, -1000, 1000); });
    attempt([&] { c.get_number(key, 0.0, -1.0, 1.0); });
    attempt([&] { c.get_bool(key); });
    attempt([&] { c.get_numbers(key); });
    attempt([&] { c.get_strings(key); });
    attempt([&] { c.get_choice(key, "a", {"a", "b"}); });
    attempt([&] { c.get_path(key, false); });
    attempt([&] {
      for (const Config& t : c.get_tables(key)) walk(t, depth + 1, merge);
    });
  }
  attempt([&] { c.check_all_used(); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = cgda::fuzz::split(cgda::fuzz::as_text(data, size), "\n%%\n");
  const auto main_file = cgda::fuzz::write_file("main.toml", parts[0]);
  cgda::fuzz::write_file("base.toml", parts.size() > 1 ? parts[1] : std::string_view{});
  attempt([&] { walk(Config::parse(parts[0], "fuzz.toml"), 0); });
  attempt([&] {
    Config c = Config::load(main_file);
    if (parts.size() > 2) {
      // One line at a time through the tools' own --set parser, so that a
      // refused line leaves the others applied.
      for (std::string_view line : cgda::fuzz::split(parts[2], "\n"))
        attempt([&] { c.apply_sets({std::string(line)}); });
    }
    walk(c, 0);
  });
  return 0;
}
