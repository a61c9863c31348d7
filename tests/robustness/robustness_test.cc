// The catalogue of bad inputs (catalogue.h), one test per case: the tool
// runs in a fresh folder holding the case's inputs; it must exit with the
// expected status, say what is wrong (a regex on stderr) in a short message
// (no megabytes of echoed input), and leave the folder exactly as it was:
// no file created, replaced or left half-written (every entry's type, bytes
// and link target compared before and after).

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "catalogue.h"
#include "test_files.h"

namespace cgda::robustness {
namespace {

using ::testing::ContainsRegex;

const fs::path kBin = fs::path(CGDA_BINARY_DIR) / "bin";

// What a folder holds: relative path -> type and contents (bytes of a
// file, target of a link). Links are not followed.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path& p = it->path();
    const std::string rel = fs::relative(p, dir).string();
    const auto st = it->symlink_status();
    if (fs::is_symlink(st)) {
      out[rel] = "link -> " + fs::read_symlink(p).string();
    } else if (fs::is_directory(st)) {
      out[rel] = "folder";
    } else if (fs::is_fifo(st)) {
      out[rel] = "fifo";
    } else if (fs::is_regular_file(st)) {
      const std::string bytes = test::read_file(p);
      // The bytes themselves unless huge (a 50 MiB input): then size and hash.
      out[rel] = bytes.size() <= 4096
                     ? "file " + bytes
                     : "file of " + std::to_string(bytes.size()) + " bytes, hash " +
                           std::to_string(std::hash<std::string>{}(bytes));
    } else {
      out[rel] = "other";
    }
  }
  return out;
}

class Robustness : public ::testing::TestWithParam<Case> {};

}  // namespace

// How a case shows in GoogleTest's messages: its command line.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.tool;
  for (const auto& a : c.args) *os << " " << (a.size() > 80 ? a.substr(0, 80) + "..." : a);
}

namespace {

TEST_P(Robustness, Case) {
  const Case& c = GetParam();
  const fs::path exe = kBin / c.tool;
  if (!fs::exists(exe) && c.tool == "cgda-dds-bench") GTEST_SKIP() << "built with the benchmarks only";
  ASSERT_TRUE(fs::exists(exe)) << exe << " is not built";

  test::TempDir tmp;
  const fs::path work = tmp.path() / "work", io = tmp.path() / "io";
  fs::create_directories(work);
  fs::create_directories(io);
  if (c.setup) c.setup(work);
  const auto before = snapshot(work);

  // No plugin from the environment; a bound on the time so that a tool
  // that hangs (a FIFO nobody reads, a duration that never ends) fails
  // the case instead of the suite.
  std::string cmd = "cd " + test::shell_quote(work.string()) + " && CGDA_PLUGIN_PATH= CGDA_DOMAIN=30 timeout -k 5 120 " +
                    test::shell_quote(exe.string());
  for (const std::string& a : c.args) cmd += " " + test::shell_quote(a);
  const test::CommandResult r = test::run_command(cmd, io);

  EXPECT_NE(r.status, 124) << "timed out\n" << r.err;
  if (c.status == kAny) {
  } else if (c.status == kFails) {
    EXPECT_NE(r.status, 0) << "stderr:\n" << r.err.substr(0, 2000);
  } else {
    EXPECT_EQ(r.status, c.status) << "stderr:\n" << r.err.substr(0, 2000);
  }
  EXPECT_THAT(r.err, ContainsRegex(c.error));
  // A message quotes at most an excerpt of bad input.
  EXPECT_LT(r.err.size(), 4096u) << r.err.substr(0, 2000);
  if (c.check) {
    c.check(work);
  } else {
    EXPECT_EQ(snapshot(work), before) << "the tool created, replaced or changed a file";
  }
}

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (auto part : {config_cases, file_cases, cli_cases})
    for (Case& c : part()) out.push_back(std::move(c));
  return out;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, Robustness, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// The issue asks for at least 60; the names must be distinct (ctest names).
TEST(RobustnessCatalogue, HoldsAtLeastSixtyDistinctCases) {
  const auto cases = all_cases();
  EXPECT_GE(cases.size(), 60u);
  std::map<std::string, int> names;
  for (const auto& c : cases) EXPECT_EQ(++names[c.name], 1) << c.name;
}

}  // namespace
}  // namespace cgda::robustness
