// cgda-generalize, cgda-recognize and cgda-experiment run as processes, as a
// user runs them.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>
#include <gtest/gtest.h>

#include "cgda/action_model.h"
#include "cgda/recognition.h"
#include "test_files.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::ContainsRegex;
using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using test::read_file;

const fs::path kBin = fs::path(CGDA_BINARY_DIR) / "bin";
const fs::path kRepo = fs::path(CGDA_SOURCE_DIR);
const fs::path kIcra = fs::path(CGDA_SHARED_DIR) / "datasets" / "icra2018";
const fs::path kDemos = kRepo / "tests" / "data" / "demos";
const fs::path kRecognition = kRepo / "tests" / "data" / "recognition";

class Tools : public ::testing::Test {
 protected:
  using Result = test::CommandResult;

  // Runs bin/tool with args in folder cwd; no shell expansion of the args.
  Result run(const std::string& tool, const std::vector<std::string>& args, const fs::path& cwd) {
    const fs::path exe = kBin / tool;
    EXPECT_TRUE(fs::exists(exe)) << exe << " is not built (build the target " << tool << ")";
    std::string cmd = "cd " + test::shell_quote(cwd.string()) + " && " + test::shell_quote(exe.string());
    for (const std::string& a : args) cmd += " " + test::shell_quote(a);
    return test::run_command(cmd, tmp_.path());
  }

  fs::path write(const std::string& name, const std::string& text) { return tmp_.write(name, text); }

  test::TempDir tmp_;
};

double parse_output(const std::string& out) {
  double v = NAN;
  const auto [ptr, ec] = std::from_chars(out.data(), out.data() + out.size(), v);
  EXPECT_EQ(ec, std::errc{}) << out;
  EXPECT_EQ(std::string(ptr), "\n") << out;
  return v;
}

// ---------------------------------------------------------------- every tool

// The tools: one a source file of the framework's apps, DDS apps and benchmarks.
std::vector<std::string> all_tools() {
  std::vector<std::string> out;
  for (const char* dir : {"framework/apps", "framework/dds/apps", "framework/dds/bench"}) {
    if (!fs::is_directory(kRepo / dir)) continue;
    for (const auto& e : fs::directory_iterator(kRepo / dir))
      if (e.path().extension() == ".cc") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Every tool: a usage error exits 2 and names the option; --version prints
// the project's version; usage lines name the tool, not its path.
TEST_F(Tools, EveryToolSharesTheCommandLine) {
  const auto tools = all_tools();
  ASSERT_GE(tools.size(), 8u);
  for (const std::string& tool : tools) {
    SCOPED_TRACE(tool);
    if (!fs::exists(kBin / tool) && tool == "cgda-dds-bench") continue;  // built with the benchmarks only
    const Result bad = run(tool, {"--no-such-option"}, tmp_.path());
    EXPECT_EQ(bad.status, 2) << bad.err;
    EXPECT_EQ(bad.out, "");
    EXPECT_THAT(bad.err, AllOf(StartsWith(tool + ": error: "), HasSubstr("unknown option '--no-such-option'"),
                               HasSubstr("run " + tool + " --help")));
    const Result bad_value = run(tool, {"--no-such-option=3"}, tmp_.path());
    EXPECT_EQ(bad_value.status, 2) << bad_value.err;
    EXPECT_THAT(bad_value.err, HasSubstr("'--no-such-option"));
    const Result version = run(tool, {"--version"}, tmp_.path());
    EXPECT_EQ(version.status, 0) << version.err;
    EXPECT_EQ(version.out, tool + " " + CGDA_VERSION + "\n");
    const Result help = run(tool, {"--help"}, tmp_.path());
    EXPECT_EQ(help.status, 0) << help.err;
    EXPECT_THAT(help.out, AllOf(HasSubstr("Usage: " + tool + " "), HasSubstr("--version"), Not(HasSubstr("bin/"))));
  }
  // The DDS tests' peer process is a test helper, not a tool: not in bin/.
  EXPECT_FALSE(fs::exists(kBin / "cgda_dds_peer"));
  // Nor are the benchmarks (build/bench/).
  EXPECT_FALSE(fs::exists(kBin / "oet_bench"));
  EXPECT_FALSE(fs::exists(kBin / "simbody_bench"));
}

// ---------------------------------------------------------------- cgda-generalize

TEST_F(Tools, GeneralizeHelp) {
  const Result r = run("cgda-generalize", {"--help"}, tmp_.path());
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.out, AllOf(HasSubstr("--tmin"), HasSubstr("--out"), HasSubstr("--names"), HasSubstr("GLOB:FIELDS"),
                           HasSubstr("D_time is the mean"), HasSubstr("rounded up to whole seconds")));
}

TEST_F(Tools, RegeneratesTheCommittedPaintModel) {
  const Result r = run("cgda-generalize",
                       {"--tmin", "10", "--names", "painted_percent", "paint/paintSquaresOnScreen/*.csv:2"}, kIcra);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "n=13 D_time=131.75 demonstrations=4\n");
  EXPECT_EQ(r.out, read_file(kRepo / "configs" / "models" / "paint.txt"));
  const ActionModel model = read_action_model(kRepo / "configs" / "models" / "paint.txt");
  EXPECT_EQ(model.n(), 13);
  EXPECT_EQ(model.m(), 1);
  EXPECT_EQ(model.feature_names, std::vector<std::string>{"painted_percent"});
}

TEST_F(Tools, RegeneratesTheCommittedReachModel) {
  const Result r = run("cgda-generalize", {"--tmin", "2", "--names", "ee_x,ee_y,ee_z", "iron/teo/rightArm/*.csv:2,3,4"},
                       kIcra);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "n=13 D_time=27.25 demonstrations=4\n");
  EXPECT_EQ(r.out, read_file(kRepo / "configs" / "models" / "reach.txt"));
}

TEST_F(Tools, RegeneratesTheCommittedIronModel) {
  const Result r = run("cgda-generalize",
                       {"--tmin", "3", "--names", "ee_x,ee_y,ee_z,fz", "iron/teo/rightArm/*.csv:2,3,4",
                        "iron/jr3/*.csv:4"},
                       kIcra);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "n=9 D_time=27.25 demonstrations=4\n");
  EXPECT_EQ(r.out, read_file(kRepo / "configs" / "models" / "iron.txt"));
  const ActionModel model = read_action_model(kRepo / "configs" / "models" / "iron.txt");
  EXPECT_EQ(model.n(), 9);
  EXPECT_EQ(model.m(), 4);
  EXPECT_EQ(model.feature_names, (std::vector<std::string>{"ee_x", "ee_y", "ee_z", "fz"}));
}

TEST_F(Tools, OutWritesTheSameBytesAsStdout) {
  const fs::path out = tmp_.path() / "paint.txt";
  const Result r = run("cgda-generalize",
                       {"--tmin", "10", "--out", out.string(), "--names", "painted_percent",
                        "paint/paintSquaresOnScreen/*.csv:2"},
                       kIcra);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "n=13 D_time=131.75 demonstrations=4\n");
  EXPECT_EQ(read_file(out), read_file(kRepo / "configs" / "models" / "paint.txt"));
}

TEST_F(Tools, GeneralizesTheHandMadeDataset) {
  const Result r = run("cgda-generalize", {"--tmin", "1.25", "a/*.txt:2,3", "b/*.txt:2"}, kDemos);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "n=3 D_time=4 demonstrations=3\n");
  EXPECT_THAT(r.out, HasSubstr("# made by: cgda-generalize --tmin 1.25 'a/*.txt:2,3' 'b/*.txt:2'\n"));
  const ActionModel model = read_action_model(write("model.txt", r.out));
  ASSERT_EQ(model.n(), 3);
  ASSERT_EQ(model.m(), 3);
  EXPECT_TRUE(model.feature_names.empty());
  // The values worked out by hand in action_model_test.cc.
  EXPECT_DOUBLE_EQ(model.goals(0, 0), 26.6);
  EXPECT_DOUBLE_EQ(model.goals(1, 0), 55.4);
  EXPECT_DOUBLE_EQ(model.goals(2, 0), 90.25);
  EXPECT_DOUBLE_EQ(model.goals(2, 1), 27.875);
  EXPECT_DOUBLE_EQ(model.goals(1, 2), 5.0);
}

TEST_F(Tools, GeneralizeErrors) {
  auto expect_error = [&](const std::vector<std::string>& args, const fs::path& cwd, const std::string& text) {
    const Result r = run("cgda-generalize", args, cwd);
    EXPECT_NE(r.status, 0) << text;
    EXPECT_EQ(r.out, "") << text;
    EXPECT_THAT(r.err, AllOf(StartsWith("cgda-generalize: error: "), HasSubstr(text)));
  };
  expect_error({"a/*.txt:2"}, kDemos, "--tmin is required");
  expect_error({"--tmin", "1"}, kDemos, "SOURCE is required");
  expect_error({"--tmin", "abc", "a/*.txt:2"}, kDemos, "--tmin");
  expect_error({"--tmin", "-1", "a/*.txt:2"}, kDemos, "T_min: expected a positive number of seconds, found -1");
  expect_error({"--tmin", "1", "a/*.txt"}, kDemos, "expected GLOB:FIELDS");
  expect_error({"--tmin", "1", "a/*.txt:"}, kDemos, "expected comma-separated field numbers");
  expect_error({"--tmin", "1", "c/*.txt:2"}, kDemos, "glob 'c/*.txt' matches no file");
  expect_error({"--tmin", "100", "a/*.txt:2"}, kDemos, "demonstrations shorter than T_min");
  expect_error({"--tmin", "1", "--names", "x,y", "a/*.txt:2"}, kDemos, "--names: 2 names given for 1 feature");
  expect_error({"--tmin", "1", "--names", "x,,z", "a/*.txt:2"}, kDemos, "name 2 is empty");
  expect_error({"--tmin", "1", "--out", (tmp_.path() / "no" / "m.txt").string(), "a/*.txt:2"}, kDemos,
               "cannot create a temporary file");
  EXPECT_FALSE(fs::exists(tmp_.path() / "no"));
  write("bad/1.csv", "0 0 1\n0 1 2\n0 2 3\n");
  write("bad/2.csv", "0 0 1\n0 1 x\n");
  expect_error({"--tmin", "1", "bad/*.csv:2"}, tmp_.path(),
               "bad/2.csv:2: field 2: expected a number, found 'x'");
  write("short/1.csv", "0 0 1\n0 1\n");
  expect_error({"--tmin", "1", "short/*.csv:2"}, tmp_.path(),
               "short/1.csv:2: expected at least 3 fields, found 2");
}

// An --out that is one of the demonstrations (by any name: the same path,
// another spelling, a hard link) is refused before anything is read or
// written, and the demonstration is left as it was.
TEST_F(Tools, GeneralizeRefusesToWriteOverAnInput) {
  const fs::path demo = write("in/demo-1.txt", test::read_file(kDemos / "a" / "demo-1.txt"));
  write("in/demo-2.txt", test::read_file(kDemos / "a" / "demo-2.txt"));
  const std::string before = test::read_file(demo);
  fs::create_hard_link(demo, tmp_.path() / "linked.txt");
  for (const std::string& out : {demo.string(), std::string("in/../in/demo-1.txt"), std::string("linked.txt")}) {
    const Result r = run("cgda-generalize", {"--tmin", "1", "--out", out, "in/*.txt:2"}, tmp_.path());
    EXPECT_EQ(r.status, 1) << out;
    EXPECT_THAT(r.err, AllOf(HasSubstr(out + ": cannot write the action model: it is the input"),
                             HasSubstr("demo-1.txt"), HasSubstr("choose another output file")))
        << out;
    EXPECT_EQ(test::read_file(demo), before) << out;
  }
  // Another file is written as before.
  const Result ok = run("cgda-generalize", {"--tmin", "1", "--out", "model.txt", "in/*.txt:2"}, tmp_.path());
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(fs::is_regular_file(tmp_.path() / "model.txt"));
}

// --timings says where a run's time went, each phase once, in order, on
// stderr (stdout stays the run's), and the phases add up to the total.
TEST_F(Tools, HostTimingsNameEveryPhaseAndAddUp) {
  const std::string config = (kRepo / "configs" / "paint.toml").string();
  const Result r = run("cgda-host", {"--config", config, "--no-dds", "--quiet", "--timings"}, tmp_.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const std::vector<std::string> phases = {"before main", "config read", "host: action model", "host: features",
                                           "host: simulator", "host: robot", "host: feature paths checked",
                                           "host: the mind checked", "outputs opened", "the run",
                                           "summary and report", "teardown", "total from main"};
  std::size_t at = 0;
  for (const auto& p : phases) {
    const std::size_t found = r.err.find(p, at);
    ASSERT_NE(found, std::string::npos) << "no phase '" << p << "' after the previous one in:\n" << r.err;
    at = found;
  }
  // Every line after the first is "  WHAT  N ms"; all but before-main and
  // the total add up to the total (to the printed rounding).
  std::istringstream lines(r.err);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "cgda-host: timings");
  double sum = 0, total = -1;
  const std::regex row(R"(^  (.+?) +([0-9]+\.[0-9]) ms$)");
  while (std::getline(lines, line)) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(line, m, row)) << line;
    const double ms = std::stod(m[2]);
    if (m[1] == "total from main") total = ms;
    else if (m[1].str().rfind("before main", 0) != 0) sum += ms;
  }
  EXPECT_GT(total, 0);
  EXPECT_NEAR(sum, total, 0.1 * 14);
}

// cgda-host checks its outputs before it loads or runs anything: a
// missing folder, a folder, a device, the config itself are refused with
// the system's reason and exit 2, and nothing is created.
TEST_F(Tools, HostChecksItsOutputsBeforeTheRun) {
  const std::string config = (kRepo / "configs" / "paint.toml").string();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--report", "/nonexistent/r.json"},
       "/nonexistent/r.json: cannot write the run report: its folder '/nonexistent': No such file or directory"},
      {{"--report", tmp_.path().string()}, "cannot write the run report: it is a directory"},
      {{"--report", "/dev/null"}, "/dev/null: cannot write the run report: it is a device"},
      {{"--report", config}, "cannot write the run report: it is the input"},
      {{"--log", "/nonexistent/steps.jsonl"}, "/nonexistent/steps.jsonl: cannot write the step log: its folder"},
      {{"--log", "/dev/null"}, "cannot write the step log: it is a device"},
      {{"--report", "same.json", "--log", "same.json"}, "--report and --log name the same file"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"--config", config, "--no-dds"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = run("cgda-host", args, tmp_.path());
    EXPECT_EQ(r.status, 2) << c.message << "\n" << r.err;
    EXPECT_THAT(r.err, AllOf(StartsWith("cgda-host: error: "), HasSubstr(c.message))) << r.err;
    EXPECT_THAT(r.out, Not(HasSubstr("goal 1/"))) << "a motor execution ran: " << r.out;
  }
  EXPECT_TRUE(fs::is_regular_file(config));
  EXPECT_FALSE(fs::exists(tmp_.path() / "same.json"));
}

// --data-dir (else CGDA_DATA) is the folder the globs are relative to; a
// missing one is an error naming it.
TEST_F(Tools, GeneralizeReadsTheDataDir) {
  const Result here = run("cgda-generalize", {"--tmin", "1", "a/*.txt:2"}, kDemos);
  ASSERT_EQ(here.status, 0) << here.err;
  const Result flag = run("cgda-generalize", {"--data-dir", kDemos.string(), "--tmin", "1", "a/*.txt:2"}, tmp_.path());
  ASSERT_EQ(flag.status, 0) << flag.err;
  EXPECT_EQ(flag.out, here.out);
  const std::string exe = (kBin / "cgda-generalize").string();
  const auto env = test::run_command("cd " + test::shell_quote(tmp_.path().string()) + " && CGDA_DATA=" +
                                         test::shell_quote(kDemos.string()) + " " + test::shell_quote(exe) +
                                         " --tmin 1 'a/*.txt:2'",
                                     tmp_.path());
  ASSERT_EQ(env.status, 0) << env.err;
  EXPECT_EQ(env.out, here.out);
  const Result missing = run("cgda-generalize", {"--data-dir", "no-such-folder", "--tmin", "1", "a/*.txt:2"}, tmp_.path());
  EXPECT_EQ(missing.status, 1);
  EXPECT_THAT(missing.err, AllOf(HasSubstr("--data-dir 'no-such-folder': no such folder"), HasSubstr("algorithms.md")));
  const auto missing_env = test::run_command("cd " + test::shell_quote(tmp_.path().string()) +
                                                 " && CGDA_DATA=/no/such/folder " + test::shell_quote(exe) +
                                                 " --tmin 1 'a/*.txt:2'",
                                             tmp_.path());
  EXPECT_EQ(missing_env.status, 1);
  EXPECT_THAT(missing_env.err, HasSubstr("CGDA_DATA '/no/such/folder': no such folder"));
}

// ---------------------------------------------------------------- cgda-recognize

TEST_F(Tools, RecognizeHelp) {
  const Result r = run("cgda-recognize", {"--help"}, tmp_.path());
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.out, AllOf(HasSubstr("--model"), HasSubstr("--observed"), HasSubstr("--mode"), HasSubstr("--scales")));
}

TEST_F(Tools, RecognizeHandMadeCases) {
  // goals.txt: (2,20), (3,30), (5,50); observed.txt: (1,10), (4,40). Per feature
  // the 2x3 DTW is 3 (a) and 30 (b); scaled by (1,10) both are 3. Multivariate:
  // each local cost is |da| sqrt(101), or |da| sqrt(2) scaled.
  const std::vector<std::string> files{"--model", "goals.txt", "--observed", "observed.txt"};
  auto recognize = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = files;
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = run("cgda-recognize", args, kRecognition);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    return parse_output(r.out);
  };
  EXPECT_EQ(recognize({}), 33.0);
  EXPECT_EQ(recognize({"--mode", "independent", "--scales", "1,10"}), 6.0);
  EXPECT_DOUBLE_EQ(recognize({"--mode", "multivariate"}), 3 * std::sqrt(101.0));
  EXPECT_DOUBLE_EQ(recognize({"--mode", "multivariate", "--scales", "1,10"}), 3 * std::sqrt(2.0));
}

TEST_F(Tools, RecognizePrintsTheLibrarysValueExactly) {
  const fs::path model_file = kRepo / "configs" / "models" / "iron.txt";
  const ActionModel model = read_action_model(model_file);
  // An "observation": the model with goals repeated and shifted a little.
  ActionModel observed;
  observed.goals.resize(2 * model.n(), model.m());
  for (int j = 0; j < model.n(); ++j) {
    observed.goals.row(2 * j) = model.goals.row(j);
    observed.goals.row(2 * j + 1) = model.goals.row(j) + Eigen::RowVector4d(0.01, -0.02, 0.003, 1.5);
  }
  const fs::path observed_file = tmp_.path() / "observed.txt";
  write_action_model(observed, observed_file);
  const Eigen::Vector4d scales(1, 1, 1, 300);
  const Result r = run("cgda-recognize",
                       {"--model", model_file.string(), "--observed", observed_file.string(), "--scales", "1,1,1,300"},
                       tmp_.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(parse_output(r.out), discrepancy(observed.goals, model.goals, scales));
  EXPECT_GT(parse_output(r.out), 0.0);

  const Result same =
      run("cgda-recognize", {"--model", model_file.string(), "--observed", model_file.string()}, tmp_.path());
  ASSERT_EQ(same.status, 0) << same.err;
  EXPECT_EQ(same.out, "0\n");
}

TEST_F(Tools, RecognizeErrors) {
  auto expect_error = [&](const std::vector<std::string>& args, const std::string& text) {
    const Result r = run("cgda-recognize", args, kRecognition);
    EXPECT_NE(r.status, 0) << text;
    EXPECT_EQ(r.out, "") << text;
    EXPECT_THAT(r.err, AllOf(StartsWith("cgda-recognize: error: "), HasSubstr(text)));
  };
  expect_error({"--observed", "observed.txt"}, "--model is required");
  expect_error({"--model", "goals.txt"}, "--observed is required");
  expect_error({"--model", "nope.txt", "--observed", "observed.txt"}, "nope.txt: cannot read action model file");
  expect_error({"--model", "goals.txt", "--observed", "observed.txt", "--mode", "dtw"}, "--mode");
  expect_error({"--model", "goals.txt", "--observed", "observed.txt", "--scales", "1"},
               "--scales: 1 scales given for 2 features");
  expect_error({"--model", "goals.txt", "--observed", "observed.txt", "--scales", "1,abc"},
               "scale 2: expected a number, found 'abc'");
  expect_error({"--model", "goals.txt", "--observed", "observed.txt", "--scales", "1,-3"},
               "scale 1 is -3; expected a positive finite number");
  const fs::path one = write("one.txt", "1\n2\n");
  expect_error({"--model", "goals.txt", "--observed", one.string()},
               one.string() + ": 1 feature columns; expected 2 as in the model goals.txt");
  const fs::path bad = write("bad.txt", "1 2\n3\n");
  expect_error({"--model", "goals.txt", "--observed", bad.string()},
               bad.string() + ":2: expected 2 columns (as on line 1), found 1");
}

// ---------------------------------------------------------------- cgda-experiment

// A toy run on the test plugins (the reach world of host_test), two features.
class Experiment : public Tools {
 protected:
  fs::path write_config() {
    write("model.txt", "# features: reach first\n0.2 0.1\n0.4 0.2\n");
    const fs::path plugins = fs::path(CGDA_BINARY_DIR) / "lib/cgda/test-plugins";
    return write("toy.toml",
                 "[plugins]\npaths = [\"" + plugins.string() +
                     "\"]\n"
                     "[action]\nname = \"reach\"\nmodel = \"model.txt\"\nscales = [0.1, 0.1]\n"
                     "[[features]]\nplugin = \"testfeature\"\nnames = [\"reach\", \"first\"]\n"
                     "[simulator]\nplugin = \"testsimulator\"\njoints = [\"j1\", \"j2\", \"j3\"]\n"
                     "[robot]\nplugin = \"testrobot\"\njoints = [\"j3\", \"j2\", \"j1\"]\n"
                     "[genes]\njoints = [{ joint = \"j1\", lower_deg = -30.0, upper_deg = 60.0 },\n"
                     "  { joint = \"j2\", lower_deg = -60.0, upper_deg = 30.0 }]\nhold_deg = { j3 = 5.0 }\n"
                     "[optimizer]\nplugin = \"testoptimizer\"\npopulation = 6\n"
                     "[strategy]\nplugin = \"teststrategy\"\ntc = 30\ntcf = 8\ntarget = 0.05\n");
  }

  Result experiment(std::vector<std::string> args) {
    args.insert(args.begin(), {"--config", write_config().string(), "--strategies", "teststrategy", "-r", "1",
                               "--quiet"});
    return run("cgda-experiment", args, tmp_.path());
  }
};

// The number after `key` in `text` (e.g. a report's "value": ).
double number_after(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  EXPECT_NE(at, std::string::npos) << key << " not in:\n" << text;
  if (at == std::string::npos) return NAN;
  double v = NAN;
  const char* begin = text.data() + at + key.size();
  std::from_chars(begin, text.data() + text.size(), v);
  return v;
}

std::vector<std::string> csv_row(const std::string& text, int row) {
  std::istringstream lines(text);
  std::string line;
  for (int i = 0; i <= row; ++i) std::getline(lines, line);
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST_F(Experiment, TablesHaveAColumnPerFeatureNamedByIt) {
  const Result r = experiment({"--out", "out"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = read_file(tmp_.path() / "out" / "table.md");
  EXPECT_THAT(md, HasSubstr("| Strategy | Evaluations | Fitness f | DTW discrepancy | RIT mean [s] | "
                            "RIT median [s] | Goals reached | reach | first | reach mean \\|error\\| | "
                            "reach max \\|error\\| | first mean \\|error\\| | first max \\|error\\| |\n"));
  // Evaluations are whole numbers; the seeds and the config are named.
  EXPECT_THAT(md, ContainsRegex("\\| TESTSTRATEGY \\| [0-9]+ ± [0-9]+ \\| [0-9]+\\.[0-9]{2} ± "));
  EXPECT_THAT(md, HasSubstr("Runs: seed 1 (`--first-seed 1`, `--repetitions 1`)"));
  EXPECT_THAT(md, HasSubstr("Config: `" + (tmp_.path() / "toy.toml").string() + "`"));
  EXPECT_EQ(r.out, md);
  const std::string csv = read_file(tmp_.path() / "out" / "table.csv");
  const auto header = csv_row(csv, 0);
  const auto values = csv_row(csv, 1);
  ASSERT_EQ(header.size(), values.size());
  ASSERT_EQ(header.size(), 25u);
  EXPECT_EQ(header[13], "reach_mean");
  EXPECT_EQ(header[14], "reach_sd");
  EXPECT_EQ(header[15], "first_mean");
  EXPECT_EQ(header[16], "first_sd");
  EXPECT_EQ(header[17], "reach_abs_error_mean_mean");
  EXPECT_EQ(header[19], "reach_abs_error_max_mean");
  EXPECT_EQ(header[24], "first_abs_error_max_sd");
  // One run: the mean is the run's final value, as its report has it.
  const std::string report = read_file(tmp_.path() / "out" / "runs" / "teststrategy-1.json");
  const double reach = number_after(report, "{\"name\": \"reach\", \"value\": ");
  const double first = number_after(report, "{\"name\": \"first\", \"value\": ");
  EXPECT_NEAR(std::stod(values[13]), reach, 1e-8 * std::abs(reach));
  EXPECT_EQ(values[14], "0");
  EXPECT_NEAR(std::stod(values[15]), first, 1e-8 * std::abs(first));
  // The whole trajectory's error: the largest |error| over the goals, as
  // the report's goal records have it; the mean is no larger.
  double largest = 0;
  for (std::size_t at = report.find("\"error\": {\"reach\": "); at != std::string::npos;
       at = report.find("\"error\": {\"reach\": ", at + 1))
    largest = std::max(largest, std::abs(number_after(report.substr(at), "\"error\": {\"reach\": ")));
  EXPECT_GT(largest, 0.0);
  EXPECT_NEAR(std::stod(values[19]), largest, 1e-8 * largest);
  EXPECT_LE(std::stod(values[17]), std::stod(values[19]));
  EXPECT_TRUE(fs::exists(tmp_.path() / "out" / "goals.png"));
  // The mind against the world: the test strategy predicts nothing, so no plot.
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "mind.png"));
  // The SVG beside it: a document with a band per strategy and its note.
  const std::string svg = read_file(tmp_.path() / "out" / "goals.svg");
  EXPECT_THAT(svg, StartsWith("<?xml"));
  EXPECT_THAT(svg, EndsWith("</svg>\n"));
  EXPECT_THAT(svg, HasSubstr("<polygon class=\"band\""));
  EXPECT_THAT(svg, HasSubstr("TESTSTRATEGY mean ± sd"));
  EXPECT_THAT(svg, HasSubstr("Bands: mean ± sd over seed 1"));
}

// [action] units label the feature columns and the plots' axes.
TEST_F(Experiment, UnitsLabelTheFeatures) {
  const fs::path config = write_config();
  std::string text = read_file(config);
  text.replace(text.find("scales = "), 0, "units = [\"m\", \"\"]\n");
  write("toy.toml", text);
  const Result r = run("cgda-experiment", {"--config", config.string(), "--strategies", "teststrategy", "-r", "2",
                                           "--quiet", "--out", "out"},
                       tmp_.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(read_file(tmp_.path() / "out" / "table.md"),
              AllOf(HasSubstr("| reach [m] | first | reach mean \\|error\\| [m] | reach max \\|error\\| [m] |"),
                    HasSubstr("Runs: seeds 1\u20132")));
  EXPECT_THAT(read_file(tmp_.path() / "out" / "goals.svg"), AllOf(HasSubstr(">reach [m]<"), HasSubstr(">first<")));
  // One unit a feature: a wrong count is the config's error.
  text.replace(text.find("units = "), std::string("units = [\"m\", \"\"]").size(), "units = [\"m\"]");
  write("toy.toml", text);
  const Result bad = run("cgda-experiment", {"--config", config.string(), "--strategies", "teststrategy", "-r", "1",
                                             "--quiet", "--out", "out2"},
                         tmp_.path());
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("expected 2 units (one per feature: reach, first), found 1"));
}

// A strategy named twice, or a --set run.seed that --first-seed would
// override, is refused before the first run, never tabulated.
TEST_F(Experiment, RefusesARepeatedStrategyAndASetSeed) {
  const Result twice = run("cgda-experiment",
                           {"--config", write_config().string(), "--strategies", "teststrategy,teststrategy", "-r",
                            "1", "--quiet", "--out", "out"},
                           tmp_.path());
  EXPECT_EQ(twice.status, 2);
  EXPECT_THAT(twice.err, HasSubstr("--strategies teststrategy,teststrategy: 'teststrategy' is named twice"));
  const Result seed = experiment({"--out", "out2", "--set", "run.seed=5"});
  EXPECT_EQ(seed.status, 2);
  EXPECT_THAT(seed.err, AllOf(HasSubstr("--set run.seed=5"), HasSubstr("give --first-seed instead")));
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "table.md"));
  EXPECT_FALSE(fs::exists(tmp_.path() / "out2" / "table.md"));
}

// Every strategy is checked before the first run: one that does not exist,
// named last, is refused before the first strategy has run (no report, no
// output folder).
TEST_F(Experiment, ChecksEveryStrategyBeforeTheFirstRun) {
  const Result r = run("cgda-experiment",
                       {"--config", write_config().string(), "--strategies", "teststrategy,nosuchstrategy", "-r", "1",
                        "--out", "out"},
                       tmp_.path());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("nosuchstrategy"));
  EXPECT_THAT(r.err, testing::Not(HasSubstr("== reach teststrategy run 1/1")));
  EXPECT_FALSE(fs::exists(tmp_.path() / "out"));
}

TEST_F(Experiment, FeaturesNamesTheColumns) {
  const Result r = experiment({"--out", "out", "--features", "first"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = read_file(tmp_.path() / "out" / "table.md");
  EXPECT_THAT(md, HasSubstr("| Goals reached | first | first mean \\|error\\| | first max \\|error\\| |\n"));
  EXPECT_THAT(md, Not(HasSubstr("reach |")));
  EXPECT_EQ(csv_row(read_file(tmp_.path() / "out" / "table.csv"), 0).back(), "first_abs_error_max_sd");

  const Result bad = experiment({"--out", "out2", "--features", "first,reech"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, AllOf(HasSubstr("--features first,reech"), HasSubstr("toy.toml has no feature 'reech'"),
                             HasSubstr("(its features: reach, first)")));
}

}  // namespace
// What a report holds that depends on time, not on the run's seed.
void erase_times(nlohmann::json& j) {
  if (j.is_object()) {
    for (const char* key : {"rit_s", "rit_mean_s", "rit_median_s", "wall_time_s"}) j.erase(key);
    for (auto& [key, value] : j.items()) erase_times(value);
  } else if (j.is_array()) {
    for (auto& value : j) erase_times(value);
  }
}

// --jobs: runs side by side, each on its own host, give the table, the CSV
// and every report of one run after another, times aside. On the shipped
// paint (the Simbody simulator, the virtual camera and its detector, DE and
// OET's evolution), two strategies and two seeds.
TEST_F(Experiment, JobsGiveTheTableAndReportsOfOneRunAfterAnother) {
  const std::string config = (kRepo / "configs" / "paint.toml").string();
  for (const char* jobs : {"1", "3"}) {
    const Result r = run("cgda-experiment",
                         {"--config", config, "--strategies", "fte,oet", "-r", "2", "--quiet", "--jobs", jobs, "--out",
                          std::string("out") + jobs},
                         tmp_.path());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  for (const char* name : {"fte-1.json", "fte-2.json", "oet-1.json", "oet-2.json"}) {
    auto one = nlohmann::json::parse(read_file(tmp_.path() / "out1" / "runs" / name));
    auto three = nlohmann::json::parse(read_file(tmp_.path() / "out3" / "runs" / name));
    EXPECT_EQ(one.at("complete"), true) << name;
    EXPECT_GT(one.at("steps").size(), 1u) << name;
    erase_times(one);
    erase_times(three);
    EXPECT_EQ(one, three) << name;
  }
  // The CSV: every column but the RIT's, and those are there.
  const std::string one = read_file(tmp_.path() / "out1" / "table.csv");
  const std::string three = read_file(tmp_.path() / "out3" / "table.csv");
  const auto header = csv_row(one, 0);
  ASSERT_EQ(header, csv_row(three, 0));
  for (int row = 1; row <= 2; ++row) {
    const auto a = csv_row(one, row), b = csv_row(three, row);
    ASSERT_EQ(a.size(), header.size());
    ASSERT_EQ(b.size(), header.size());
    for (std::size_t c = 0; c < header.size(); ++c)
      if (!header[c].starts_with("rit_")) {
        EXPECT_EQ(a[c], b[c]) << header[c] << " of row " << row;
      }
  }
  EXPECT_EQ(csv_row(one, 1)[0], "fte");
  EXPECT_EQ(csv_row(three, 2)[0], "oet");
}

// Side by side for real: with each move taking 0.5 s, the second run has
// begun before the first one ends; each progress line names its run.
TEST_F(Experiment, JobsRunSideBySideAndNameEachLine) {
  const fs::path config = write_config();
  std::string text = read_file(config);
  text.replace(text.find("[robot]\n"), 8, "[robot]\nmove_s = 0.5\n");
  write("toy.toml", text);
  const Result r = run("cgda-experiment",
                       {"--config", config.string(), "--strategies", "teststrategy", "-r", "2", "--jobs", "2", "--out",
                        "out"},
                       tmp_.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto second_began = r.err.find("== reach teststrategy run 2/2 (seed 2)");
  const auto first_ended = r.err.find("== teststrategy run 1/2 finished");
  ASSERT_NE(second_began, std::string::npos) << r.err;
  ASSERT_NE(first_ended, std::string::npos) << r.err;
  EXPECT_LT(second_began, first_ended) << r.err;
  EXPECT_THAT(r.err, HasSubstr("[teststrategy run 1/2] "));
  EXPECT_THAT(r.err, HasSubstr("[teststrategy run 2/2] "));
  EXPECT_THAT(read_file(tmp_.path() / "out" / "table.md"), HasSubstr("| TESTSTRATEGY |"));
}

// A run that fails stops the runs beside it and starts no other: no table
// is written, and the failed run's report is kept with its error. The
// error is read after the failed run's host, and the plugin that threw it,
// have gone (it once crashed there).
TEST_F(Experiment, AFailedRunWritesNoTableAndKeepsItsReport) {
  const fs::path config = write_config();
  for (const char* jobs : {"1", "2"}) {
    const std::string out = std::string("out") + jobs;
    const Result r = run("cgda-experiment",
                         {"--config", config.string(), "--strategies", "teststrategy", "-r", "3", "--jobs", jobs,
                          "--set", "robot.fail_after=1", "--out", out},
                         tmp_.path());
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("cgda-experiment: error: testrobot: motor execution 2 failed (fail_after = 1)"));
    EXPECT_FALSE(fs::exists(tmp_.path() / out / "table.md"));
    EXPECT_FALSE(fs::exists(tmp_.path() / out / "table.csv"));
    // One after another, run 1 fails and no other starts. Side by side,
    // runs 1 and 2 are handed out together: the first to fail stops the
    // other (which may not have begun, and then has no report).
    int failed = 0;
    for (int rep = 1; rep <= 2; ++rep) {
      const fs::path file = tmp_.path() / out / "runs" / fmt::format("teststrategy-{}.json", rep);
      if (!fs::exists(file)) {
        EXPECT_TRUE(std::string(jobs) == "2" || rep == 2) << file;
        continue;
      }
      EXPECT_TRUE(std::string(jobs) == "2" || rep == 1) << file;
      const auto report = nlohmann::json::parse(read_file(file));
      EXPECT_EQ(report.at("complete"), false) << file;
      const std::string error = report.at("error").get<std::string>();
      if (error.find("motor execution 2 failed") != std::string::npos)
        ++failed;
      else
        EXPECT_THAT(error, HasSubstr("stopped by the failure of teststrategy run")) << file;
    }
    EXPECT_GE(failed, 1);
    EXPECT_TRUE(fs::exists(tmp_.path() / out / "runs" / "teststrategy-1.json") ||
                fs::exists(tmp_.path() / out / "runs" / "teststrategy-2.json"));
    EXPECT_FALSE(fs::exists(tmp_.path() / out / "runs" / "teststrategy-3.json")) << r.err;
  }
}

// The mean DTW discrepancy of the reports in a folder.
double mean_discrepancy(const fs::path& runs) {
  double sum = 0;
  int n = 0;
  for (const auto& entry : fs::directory_iterator(runs)) {
    const auto report = nlohmann::json::parse(read_file(entry.path()));
    sum += report.at("discrepancy").get<double>();
    ++n;
  }
  EXPECT_GT(n, 0) << runs;
  return sum / n;
}

// --grid with --select-seeds and --report-seeds: every combination runs on
// the selection seeds only, the one with the lowest mean discrepancy there
// (recomputed here from its reports) is chosen, and the table reports it
// on the report seeds only, saying how it was chosen.
TEST_F(Experiment, AGridIsChosenOnSelectionSeedsAndReportedOnOthers) {
  const Result r = run("cgda-experiment",
                       {"--config", write_config().string(), "--strategies", "teststrategy", "--grid",
                        "strategy.tc=2,30", "--grid", "strategy.tcf=2,8", "--select-seeds", "3-5", "--report-seeds",
                        "1-2", "--jobs", "2", "--quiet", "--out", "out"},
                       tmp_.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path out = tmp_.path() / "out";
  // Four combinations, the last axis fastest, each on seeds 3, 4 and 5.
  std::size_t best = 0;
  double best_value = 0;
  for (std::size_t k = 1; k <= 4; ++k) {
    const fs::path runs = out / "selection" / std::to_string(k) / "runs";
    for (int rep = 1; rep <= 3; ++rep) {
      const auto report = nlohmann::json::parse(read_file(runs / fmt::format("teststrategy-{}.json", rep)));
      EXPECT_EQ(report.at("seed"), 2 + rep);
    }
    const double d = mean_discrepancy(runs);
    if (best == 0 || d < best_value) best = k, best_value = d;
  }
  const char* combos[] = {"", "strategy.tc=2`, `--set strategy.tcf=2", "strategy.tc=2`, `--set strategy.tcf=8",
                          "strategy.tc=30`, `--set strategy.tcf=2", "strategy.tc=30`, `--set strategy.tcf=8"};
  const std::string selection = read_file(out / "selection.md");
  EXPECT_THAT(selection, HasSubstr("chosen by the lowest mean DTW discrepancy"));
  EXPECT_THAT(selection, HasSubstr("| " + std::to_string(best) + " |"));
  EXPECT_EQ(std::count(selection.begin(), selection.end(), '*'), 4) << selection;  // one **chosen**
  const auto chosen_row = csv_row(read_file(out / "selection.csv"), static_cast<int>(best));
  EXPECT_EQ(chosen_row.back(), "1");
  // The table: the report seeds only, with the choice.
  const std::string md = read_file(out / "table.md");
  EXPECT_THAT(md, HasSubstr("Runs: seeds 1–2"));
  EXPECT_THAT(md, HasSubstr(std::string("TESTSTRATEGY with `--set ") + combos[best] + "`."));
  EXPECT_THAT(md, HasSubstr("Options chosen on other seeds"));
  EXPECT_THAT(md, HasSubstr("This table reports those choices on seeds 1–2 only."));
  EXPECT_EQ(r.out, md);
  for (int rep = 1; rep <= 2; ++rep)
    EXPECT_EQ(nlohmann::json::parse(read_file(out / "runs" / fmt::format("teststrategy-{}.json", rep))).at("seed"),
              rep);
  EXPECT_FALSE(fs::exists(out / "runs" / "teststrategy-3.json"));
}

// A grid alone: every combination on the table's seeds, side by side.
TEST_F(Experiment, AGridAloneTabulatesEveryCombination) {
  const Result r = run("cgda-experiment",
                       {"--config", write_config().string(), "--strategies", "teststrategy", "-r", "2", "--grid",
                        "strategy.tc=2,30", "--quiet", "--out", "out"},
                       tmp_.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string grid = read_file(tmp_.path() / "out" / "grid.md");
  EXPECT_THAT(grid, HasSubstr("| # | `strategy.tc` | Strategy | Evaluations | DTW discrepancy | Goals reached |\n"));
  EXPECT_THAT(grid, HasSubstr("| 1 | 2 | TESTSTRATEGY |"));
  EXPECT_THAT(grid, HasSubstr("| 2 | 30 | TESTSTRATEGY |"));
  EXPECT_THAT(grid, Not(HasSubstr("chosen")));
  EXPECT_TRUE(fs::exists(tmp_.path() / "out" / "grid" / "2" / "table.md"));
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "table.md"));
}

// Seeds chosen on are never the seeds reported on, and the flags go together.
TEST_F(Experiment, GridMistakesAreRefusedBeforeAnyRun) {
  const fs::path config = write_config();
  const auto refused = [&](std::vector<std::string> args, const std::string& why) {
    args.insert(args.begin(), {"--config", config.string(), "--strategies", "teststrategy", "--out", "out"});
    const Result r = run("cgda-experiment", args, tmp_.path());
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(why));
    EXPECT_FALSE(fs::exists(tmp_.path() / "out")) << why;
  };
  refused({"--grid", "strategy.tc=2,30", "--select-seeds", "1-20", "--report-seeds", "15-30"},
          "--select-seeds 1-20 and --report-seeds 15-30 overlap");
  refused({"--select-seeds", "21-40", "--report-seeds", "1-20"}, "give --grid");
  refused({"--grid", "strategy.tc=2,30", "--select-seeds", "21-40"}, "--select-seeds needs --report-seeds");
  refused({"--grid", "strategy.tc=2,30", "--select-seeds", "21-40", "--report-seeds", "1-20", "-r", "5"},
          "leave out --first-seed and --repetitions");
  refused({"--grid", "strategy.tc"}, "--grid strategy.tc: expected KEY=V1,V2,...");
  refused({"--grid", "strategy.tc=2,,3"}, "value 2 of 'strategy.tc' is empty");
  refused({"--grid", "strategy.tc=2,30", "--select-seeds", "40-21", "--report-seeds", "1-20"},
          "the last seed 21 comes before the first 40");
  refused({"--grid", "strategy.tcc=2,30"}, "strategy.tcc");
}

#ifdef CGDA_MPIEXEC
// cgda-experiment under `mpirun -np 3`, in a private network namespace with
// loopback only, bounded in time (Open MPI as root needs its two consent
// variables). `args` are cgda-experiment's, shell-quoted here. Under
// scripts/sanitize.sh the ranks keep every ASan check but the leak check:
// Open MPI leaves allocations at MPI_Finalize in components it has already
// unloaded, whose stacks name no module a suppression could match. The
// same runs in one process (every other Experiment case) are leak-checked.
// The bound ends with a SIGKILL (-k): after a rank has died, Debian's
// Open MPI launcher sometimes deadlocks inside PMIx_server_finalize, after
// it has said which rank died, with the ranks' zombies never reaped (2
// jobs in 40 under load here; a SIGTERM does not end it). A job takes
// about 2 s, so 60 s only ever ends such a hang.
test::CommandResult mpirun(const fs::path& dir, const std::vector<std::string>& args) {
  std::string inner = "export ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\" && ip link set lo up && "
                      "exec timeout -k 10 60 " +
                      std::string(CGDA_MPIEXEC) +
                      " --oversubscribe -np 3 --mca btl self,vader --mca oob_tcp_if_include lo " +
                      test::shell_quote((kBin / "cgda-experiment").string());
  for (const auto& a : args) inner += " " + test::shell_quote(a);
  return test::run_command("cd " + test::shell_quote(dir.string()) +
                               " && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 unshare -n sh -c " +
                               test::shell_quote(inner),
                           dir);
}

bool can_unshare_the_network() { return std::system("unshare -n true >/dev/null 2>&1") == 0; }

// Spread over three ranks, the runs give the reports and the table of one
// process, times aside; rank 0 writes them all.
TEST_F(Experiment, OverMpiRanksTheRunsGiveTheTableOfOneProcess) {
  if (!can_unshare_the_network()) GTEST_SKIP() << "unshare -n is not permitted here";
  const std::string config = (kRepo / "configs" / "paint.toml").string();
  const auto spread =
      mpirun(tmp_.path(), {"--config", config, "--strategies", "fte,oet", "-r", "2", "--out", "mpi"});
  ASSERT_EQ(spread.status, 0) << spread.err << spread.out;
  const Result alone = run("cgda-experiment", {"--config", config, "--strategies", "fte,oet", "-r", "2", "--quiet",
                                               "--out", "one"}, tmp_.path());
  ASSERT_EQ(alone.status, 0) << alone.err;
  // Each rank ran its share: runs 1..4 are fte-1, fte-2, oet-1, oet-2, and
  // rank k runs those i with i % 3 == k.
  EXPECT_THAT(spread.err, HasSubstr("[fte run 1/2]"));
  EXPECT_THAT(spread.err, HasSubstr("[oet run 2/2]"));
  for (const char* name : {"fte-1.json", "fte-2.json", "oet-1.json", "oet-2.json"}) {
    auto one = nlohmann::json::parse(read_file(tmp_.path() / "one" / "runs" / name));
    auto mpi = nlohmann::json::parse(read_file(tmp_.path() / "mpi" / "runs" / name));
    erase_times(one);
    erase_times(mpi);
    EXPECT_EQ(one, mpi) << name;
  }
  const std::string a = read_file(tmp_.path() / "one" / "table.csv");
  const std::string b = read_file(tmp_.path() / "mpi" / "table.csv");
  const auto header = csv_row(a, 0);
  for (int row = 1; row <= 2; ++row)
    for (std::size_t c = 0; c < header.size(); ++c)
      if (!header[c].starts_with("rit_")) {
        EXPECT_EQ(csv_row(a, row)[c], csv_row(b, row)[c]) << header[c];
      }
  // The table is printed once, by rank 0.
  const std::string md = read_file(tmp_.path() / "mpi" / "table.md");
  EXPECT_EQ(spread.out, md);
}

// A rank that dies (here rank 1, aborting at its run's second move) fails
// the whole job: a non-zero exit, Open MPI's word on which rank, and no
// table that looks complete.
TEST_F(Experiment, OverMpiARankThatDiesFailsTheJobAndLeavesNoTable) {
  if (!can_unshare_the_network()) GTEST_SKIP() << "unshare -n is not permitted here";
  const auto r = mpirun(tmp_.path(), {"--config", write_config().string(), "--strategies", "teststrategy", "-r",
                                      "3", "--set", "robot.die_after=1", "--set", "robot.die_in_rank=1", "--out",
                                      "out", "--quiet"});
  EXPECT_NE(r.status, 0) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("process rank 1"), HasSubstr("exited on signal 6")));
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "table.md"));
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "table.csv"));
}

// A run that fails in one rank is the job's error, said by rank 0, with
// every rank's report kept.
TEST_F(Experiment, OverMpiAFailedRunIsTheJobsErrorAndEveryReportIsKept) {
  if (!can_unshare_the_network()) GTEST_SKIP() << "unshare -n is not permitted here";
  const auto r = mpirun(tmp_.path(), {"--config", write_config().string(), "--strategies", "teststrategy", "-r",
                                      "3", "--set", "robot.fail_after=1", "--out", "out", "--quiet"});
  EXPECT_NE(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cgda-experiment: error: teststrategy run 1/3: testrobot: motor execution 2 failed"));
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "table.md"));
  for (int rep = 1; rep <= 3; ++rep) {
    const auto report =
        nlohmann::json::parse(read_file(tmp_.path() / "out" / "runs" / fmt::format("teststrategy-{}.json", rep)));
    EXPECT_EQ(report.at("complete"), false);
    EXPECT_THAT(report.at("error").get<std::string>(), HasSubstr("motor execution 2 failed")) << rep;
  }
}
#endif

}  // namespace cgda
