// The catalogue of bad inputs (issue 11, item 7): one row per case, each a
// real tool run in a fresh folder. Rows live in catalogue_*.cc by concern;
// robustness_test.cc runs them.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace cgda::robustness {

namespace fs = std::filesystem;

inline constexpr int kFails = -1;
inline constexpr int kAny = -2;  // any status but a timeout (the case's check() decides)

struct Case {
  std::string name;               // the test's name: letters, digits and '_'
  std::string tool;               // in build/bin, e.g. "cgda-host"
  std::vector<std::string> args;  // run in the case's folder (relative paths are there)
  int status;                     // the exit status expected, or kFails: any but 0 (and no timeout)
  std::string error;              // a regex stderr must match: the message naming the problem
  // Writes the case's inputs into its folder before the snapshot (configs
  // are copied there by with_configs()).
  std::function<void(const fs::path& dir)> setup = {};
  // Checks after the run beyond "nothing changed" (a report written through
  // a symlink); when set, the folder may change.
  std::function<void(const fs::path& dir)> check = {};
};

// The repository's configs/ (the .toml files, models/, teo/, worlds/)
// copied to DIR/configs, so that a case can --set or extend them.
void with_configs(const fs::path& dir);
// Writes `text` to DIR/name (folders made), each kHuge in it replaced by
// 50 MiB of 'x': a token no message may echo whole (made only when the
// case runs, so that the table itself stays small).
void write(const fs::path& dir, const std::string& name, const std::string& text);
// Makes DIR/name (folders made) a FIFO: an input that would hang a reader
// that opened it, or wait for a writer.
void fifo(const fs::path& dir, const std::string& name);
inline const std::string kHuge = "@HUGE@";
// The same with 8 MiB: a token in a config, whose reader refuses a file of
// more than 16 MiB (cgda/input_file.h) before it parses it.
inline const std::string kLarge = "@LARGE@";
// A toy run config (the test plugins: fast) in DIR/toy.toml and its model.
void toy_config(const fs::path& dir, const std::string& extra = {});

inline constexpr std::size_t kHugeBytes = 50u << 20;
inline constexpr std::size_t kLargeBytes = 8u << 20;

std::vector<Case> config_cases();     // configs and --set: integers, NaN, genes, limits, parts
std::vector<Case> file_cases();       // models, demonstrations, worlds, URDFs, long tokens
std::vector<Case> cli_cases();        // command lines, outputs (--report, --out)

}  // namespace cgda::robustness
