// Host and cgda-host: building a run from a config (on the test plugins'
// toy world), the run loop (RIT, steps, report), and the command line's exit
// codes and messages.
#include "cgda/host.h"

#include <algorithm>
#include <cmath>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/action_model.h"
#include "cgda/error.h"
#include "cgda/host_report.h"
#include "cgda/host_text.h"
#include "cgda/plugin.h"
#include "cgda/recognition.h"
#include "test_files.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using test::error_of;
using test::read_file;

const fs::path kTestPlugins = fs::path(CGDA_BINARY_DIR) / "lib/cgda/test-plugins";
const fs::path kHostExe = fs::path(CGDA_BINARY_DIR) / "bin/cgda-host";

// A folder with a toy config (and its model) using the test plugins.
class HostTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("model.txt", "# features: reach\n0.2\n0.4\n0.6\n0.8\n");
    dir_.write("model2.txt", "# features: reach first\n0.2 0.1\n0.4 0.2\n");
  }

  // The toy run; `extra` is appended (more tables or keys).
  fs::path write_config(const std::string& extra = {}, const std::string& robot_extra = {}) {
    const fs::path file = dir_.path() / "toy.toml";
    std::ofstream(file) << "[plugins]\npaths = [\"" << kTestPlugins.string() << "\"]\n\n"
                        << "[action]\nname = \"reach\"\nmodel = \"model.txt\"\nscales = [0.1]\n\n"
                        << "[[features]]\nplugin = \"testfeature\"\n\n"
                        << "[simulator]\nplugin = \"testsimulator\"\njoints = [\"j1\", \"j2\", \"j3\"]\n\n"
                        << "[robot]\nplugin = \"testrobot\"\njoints = [\"j3\", \"j2\", \"j1\"]\n"
                        << robot_extra << "\n"
                        << "[genes]\njoints = [\n  { joint = \"j1\", lower_deg = -30.0, upper_deg = 60.0 },\n"
                        << "  { joint = \"j2\", sign = -1.0, lower_deg = -60.0, upper_deg = 30.0 },\n]\n"
                        << "hold_deg = { j3 = 5.0 }\n\n"
                        << "[optimizer]\nplugin = \"testoptimizer\"\npopulation = 6\n\n"
                        << "[strategy]\nplugin = \"teststrategy\"\ntc = 30\ntcf = 8\ntarget = 0.05\n\n"
                        << "[run]\nseed = 7\n"
                        << extra;
    return file;
  }

  // Runs cgda-host; returns the exit status, stdout and stderr.
  using Outcome = test::CommandResult;
  Outcome host(const std::string& args, const std::string& env = "CGDA_PLUGIN_PATH=") {
    return test::run_command(env + " " + kHostExe.string() + " " + args, dir_.path());
  }

  test::TempDir dir_;
};

TEST_F(HostTest, BuildsTheRunFromTheConfig) {
  Host h = Host::from_config(write_config());
  EXPECT_EQ(h.action_name(), "reach");
  EXPECT_EQ(h.strategy_name(), "teststrategy");
  EXPECT_EQ(h.seed(), 7u);
  EXPECT_EQ(h.model().n(), 4);
  EXPECT_EQ(h.model().feature_names, (std::vector<std::string>{"reach"}));
  ASSERT_EQ(h.loaded().size(), 5u);
  EXPECT_EQ(h.loaded()[0].kind, PluginKind::feature);
  EXPECT_EQ(h.loaded()[0].name, "testfeature");
  EXPECT_EQ(h.loaded()[0].version, "1.2.3");
  EXPECT_EQ(h.loaded()[0].library, kTestPlugins / "libcgda_plugin_testfeature.so");
  EXPECT_EQ(h.loaded()[0].table, "features[0]");
  EXPECT_EQ(h.loaded()[4].kind, PluginKind::strategy);
}

TEST_F(HostTest, RunRecordsEveryMotorExecution) {
  std::ostringstream progress;
  HostOptions options;
  options.progress = &progress;
  Host h = Host::from_config(write_config(), options);
  int observed = 0;
  h.observers().push_back([&](const StepRecord& step) {
    EXPECT_EQ(step.move.goal, observed);
    ++observed;
  });
  const RunReport r = h.run();
  EXPECT_EQ(observed, 4);
  ASSERT_EQ(r.steps.size(), 4u);
  EXPECT_EQ(r.goals_reached, 4);
  EXPECT_EQ(r.n_goals, 4);
  EXPECT_EQ(r.seed, 7u);
  ASSERT_EQ(r.rit_s.size(), 4u);
  long evaluations = 0;
  Eigen::MatrixXd achieved(4, 1);
  for (int i = 0; i < 4; ++i) {
    const StepRecord& s = r.steps[static_cast<std::size_t>(i)];
    EXPECT_GE(s.rit_s, 0.0);
    EXPECT_EQ(s.rit_s, r.rit_s[static_cast<std::size_t>(i)]);
    ASSERT_EQ(s.move.joints_rad.size(), 3u);
    EXPECT_NEAR(s.move.joints_rad[2], 5.0 * std::numbers::pi / 180.0, 1e-12);  // held joint
    // The toy world: the perceived reach is the sum of the executed joints,
    // whatever order the robot lists them in.
    EXPECT_NEAR(s.features[0], std::accumulate(s.move.joints_rad.begin(), s.move.joints_rad.end(), 0.0), 1e-12);
    evaluations += s.move.evaluations;
    achieved(i, 0) = s.features[0];
  }
  EXPECT_EQ(r.evaluations, evaluations);
  Eigen::VectorXd scales(1);
  scales << 0.1;
  ASSERT_TRUE(r.discrepancy.has_value());
  EXPECT_DOUBLE_EQ(*r.discrepancy, discrepancy(achieved, h.model().goals, scales));
  // Every feature's final value, against the model's last goal X_n.
  ASSERT_EQ(r.final_features.size(), 1u);
  EXPECT_EQ(r.final_features[0].name, "reach");
  EXPECT_EQ(r.final_features[0].value, r.steps.back().features[0]);
  EXPECT_EQ(r.final_features[0].goal, 0.8);
  ASSERT_NE(r.final_feature("reach"), nullptr);
  EXPECT_EQ(r.final_feature("reach")->value, r.steps.back().features[0]);
  EXPECT_EQ(r.final_feature("painted_percent"), nullptr);
  // The optimizer reaches near every goal of this easy world.
  EXPECT_LT(*r.discrepancy, 4 * 1.0);
  const std::string text = progress.str();
  EXPECT_THAT(text, HasSubstr("[teststrategy] goal 1/4  evals "));
  EXPECT_THAT(text, HasSubstr("[teststrategy] goal 4/4  evals "));
  // Each line names the feature with its value and the goal it aimed at.
  EXPECT_THAT(text, HasSubstr(fmt::format("  reach {:.4g} (goal 0.2)\n", r.steps[0].features[0])));
  EXPECT_THAT(text, HasSubstr(fmt::format("  reach {:.4g} (goal 0.8)\n", r.steps[3].features[0])));
  EXPECT_THAT(text, HasSubstr(fmt::format(", reach {:.4g} (goal 0.8), RIT mean ", r.final_features[0].value)));
  EXPECT_THAT(text, HasSubstr(" ms, median "));
  // Each move here aims at a goal of its own: none is a retry.
  EXPECT_THAT(text, Not(HasSubstr("(retry)")));
  EXPECT_THAT(text, HasSubstr("[teststrategy] done: 4 motor executions, 4 intermediate goals (4 reached)"));
}

TEST_F(HostTest, ProgressShowsTheFeaturesTheConfigNames) {
  // Two features; [run] progress names one: only it is on the lines.
  HostOptions options;
  options.overrides = {"features[0].names=[\"reach\", \"first\"]", "action.model=\"model2.txt\"",
                       "action.scales=[0.1, 0.1]", "run.progress=[\"first\"]"};
  std::ostringstream progress;
  options.progress = &progress;
  const RunReport r = Host::from_config(write_config(), options).run();
  ASSERT_EQ(r.steps.size(), 2u);
  const std::string text = progress.str();
  EXPECT_THAT(text, HasSubstr(fmt::format("  first {:.4g} (goal 0.1)\n", r.steps[0].features[1])));
  EXPECT_THAT(text, Not(HasSubstr("  reach ")));
  // The report still has every feature, in model order.
  ASSERT_EQ(r.final_features.size(), 2u);
  EXPECT_EQ(r.final_features[0].name, "reach");
  EXPECT_EQ(r.final_features[0].goal, 0.4);
  EXPECT_EQ(r.final_features[1].name, "first");
  EXPECT_EQ(r.final_features[1].goal, 0.2);

  // By default, all of them.
  options.overrides.pop_back();
  progress.str("");
  Host::from_config(write_config(), options).run();
  EXPECT_THAT(progress.str(), AllOf(HasSubstr("  reach "), HasSubstr("  first ")));

  // An empty list shows none; a name the action lacks is an error at its key.
  options.overrides.push_back("run.progress=[]");
  progress.str("");
  Host::from_config(write_config(), options).run();
  EXPECT_THAT(progress.str(), AllOf(HasSubstr("goal 1/2"), Not(HasSubstr("  reach ")), Not(HasSubstr("  first "))));
  options.overrides.back() = "run.progress=[\"reach\", \"reech\"]";
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              AllOf(HasSubstr("--set run.progress: key 'run.progress[1]'"),
                    HasSubstr("expected a feature of the action (reach, first), found 'reech'")));
  // In the file, the message gives its line.
  const std::string plain = read_file(write_config());
  const auto line = std::count(plain.begin(), plain.end(), '\n') + 1;
  EXPECT_THAT(error_of([&] { Host::from_config(write_config("progress = [\"far\"]\n")); }),
              AllOf(HasSubstr("toy.toml:" + std::to_string(line) + ":"), HasSubstr("key 'run.progress[0]'"),
                    HasSubstr("expected a feature of the action (reach), found 'far'")));
}

TEST_F(HostTest, SameSeedSameRun) {
  const fs::path file = write_config();
  const RunReport a = Host::from_config(file).run();
  const RunReport b = Host::from_config(file).run();
  HostOptions other;
  other.seed = 8;
  const RunReport c = Host::from_config(file, other).run();
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) EXPECT_EQ(a.steps[i].move.joints_rad, b.steps[i].move.joints_rad);
  EXPECT_EQ(c.seed, 8u);
  EXPECT_NE(a.steps[0].move.joints_rad, c.steps[0].move.joints_rad);
}

TEST_F(HostTest, ReportIsJsonWithTheRun) {
  const RunReport r = Host::from_config(write_config()).run();
  const fs::path file = dir_.path() / "report.json";
  write_report(r, file);
  const std::string json = read_file(file);
  EXPECT_THAT(json, AllOf(HasSubstr("\"action\": \"reach\""), HasSubstr("\"strategy\": \"teststrategy\""),
                          HasSubstr("\"seed\": 7"), HasSubstr("\"n_goals\": 4"), HasSubstr("\"goals_reached\": 4"),
                          HasSubstr(fmt::format("\"final_features\": [{{\"name\": \"reach\", \"value\": {}, "
                                                "\"goal\": 0.8}}]",
                                                r.final_features[0].value)),
                          HasSubstr("\"rit_s\": ["),
                          HasSubstr("\"steps\": ["), HasSubstr("\"joints_rad\": ["),
                          HasSubstr("\"evaluations\": " + std::to_string(r.evaluations))));
  EXPECT_THAT(json, Not(HasSubstr("nan")));
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_.path()))
    files += e.path().filename().string().starts_with("report") ? 1 : 0;
  EXPECT_EQ(files, 1);
  EXPECT_THAT(error_of([&] { write_report(r, dir_.path() / "no/such/folder/r.json"); }),
              HasSubstr("cannot write the run report"));
}

TEST_F(HostTest, UnknownKeyInAPluginTable) {
  HostOptions options;
  options.overrides = {"optimizer.populaton=3"};
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              AllOf(HasSubstr("--set optimizer.populaton"),
                    HasSubstr("optimizer 'testoptimizer' takes no key 'populaton'"),
                    HasSubstr("did you mean 'population'?")));
  const std::string plain = read_file(write_config());
  const auto line = std::count(plain.begin(), plain.end(), '\n') + 1;
  EXPECT_THAT(error_of([&] { Host::from_config(write_config("[extra]\nkey = 1\n")); }),
              HasSubstr("toy.toml:" + std::to_string(line) + ":1: key 'extra': unknown key"));
}

TEST_F(HostTest, UnknownPluginListsThoseFound) {
  HostOptions options;
  options.overrides = {"simulator.plugin=testsimulatr"};
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              AllOf(HasSubstr("--set simulator.plugin"), HasSubstr("no simulator plugin named 'testsimulatr'"),
                    HasSubstr("did you mean 'testsimulator'?"), HasSubstr(kTestPlugins.string())));
}

TEST_F(HostTest, FeatureCountMustMatchTheModel) {
  HostOptions options;
  options.overrides = {"features[0].names=[\"reach\", \"first\"]"};
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              AllOf(HasSubstr("key 'features'"), HasSubstr("give 2 columns (reach, first)"), HasSubstr("m = 1"),
                    HasSubstr("model.txt")));
  // With a two-column model it runs; "first" is the robot's first joint (j3,
  // held at 5 deg): the robot got its joints by name.
  options.overrides.push_back("action.model=\"model2.txt\"");
  options.overrides.push_back("action.scales=[0.1, 0.1]");
  const RunReport r = Host::from_config(write_config(), options).run();
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_NEAR(r.steps[0].features[1], 5.0 * std::numbers::pi / 180.0, 1e-12);
  // Columns named in the model file must match the plugins' names.
  options.overrides = {"features[0].names=[\"first\", \"reach\"]", "action.model=\"model2.txt\""};
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              HasSubstr("names its columns (reach, first)"));
}

TEST_F(HostTest, ModelOrSourcesNotBoth) {
  HostOptions options;
  options.overrides = {"action.sources=[\"x/*.csv:2\"]", "action.t_min_s=1.0"};
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              HasSubstr("expected either 'model' or 'sources', found both"));
}

TEST_F(HostTest, GeneralizesDemonstrationsAtStartUp) {
  // The iron demonstrations' force axis (field 4 of the jr3 files) as the
  // single column: only the shape matters here.
  const std::string text = read_file(write_config());
  std::string config = text;
  const std::string model_line = "model = \"model.txt\"\nscales = [0.1]\n";
  config.replace(config.find(model_line), model_line.size(),
                 "sources = [\"iron/jr3/*.csv:4\"]\nt_min_s = 3.0\ndata_dir = \"" +
                     (fs::path(CGDA_SHARED_DIR) / "datasets/icra2018").string() + "\"\n");
  dir_.write("toy.toml", config);
  Host h = Host::from_config(dir_.path() / "toy.toml");
  EXPECT_GE(h.model().n(), 2);
  EXPECT_EQ(h.model().m(), 1);
  EXPECT_THAT(h.model_origin(), HasSubstr("generalized from"));
  // A glob matching nothing names the key.
  config.replace(config.find("iron/jr3/*.csv:4"), 16, "iron/none/*.csv:4");
  dir_.write("toy.toml", config);
  EXPECT_THAT(error_of([&] { Host::from_config(dir_.path() / "toy.toml"); }),
              AllOf(HasSubstr("key 'action.sources'"), HasSubstr("iron/none")));
}

// [action] duration_rounding: the iron arm's demonstrations give the
// paper's n = 9 with the reference's rounding up (T_min = 3 s) and 8 with
// the plain mean, as the durations computed here from the files say.
TEST_F(HostTest, DurationRoundingChoosesHowTheGoalCountIsMade) {
  const fs::path data = fs::path(CGDA_SHARED_DIR) / "datasets/icra2018";
  const auto demos = read_demonstrations(DemonstrationSource::parse((data / "iron/teo/rightArm/*.csv").string() + ":2"));
  ASSERT_EQ(demos.size(), 4u);
  double plain = 0, ceiled = 0;
  for (const auto& d : demos) {
    plain += (d.time_s.back() - d.time_s.front()) / 4;
    ceiled += std::ceil(d.time_s.back() - d.time_s.front()) / 4;
  }
  std::string config = read_file(write_config());
  const std::string model_line = "model = \"model.txt\"\nscales = [0.1]\n";
  config.replace(config.find(model_line), model_line.size(),
                 "sources = [\"iron/teo/rightArm/*.csv:2\"]\nt_min_s = 3.0\ndata_dir = \"" + data.string() + "\"\n");
  dir_.write("toy.toml", config);
  for (const char* rounding : {"ceil", "none"}) {
    HostOptions options;
    options.overrides = {std::string("action.duration_rounding=\"") + rounding + "\""};
    const Host h = Host::from_config(dir_.path() / "toy.toml", options);
    const double mean = std::string(rounding) == "ceil" ? ceiled : plain;
    EXPECT_EQ(h.model().n(), static_cast<int>(std::floor(mean / 3.0))) << rounding;
    EXPECT_EQ(h.model().n(), std::string(rounding) == "ceil" ? 9 : 8) << rounding;
  }
  // A model file's n was fixed when it was made: the key is refused there.
  HostOptions options;
  options.overrides = {"action.duration_rounding=\"none\""};
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              AllOf(HasSubstr("action.duration_rounding"), HasSubstr("applies to 'sources' only")));
}

// [action] point_metric reaches the strategies: IET's fitness of each move
// is the distance of the mind's prediction to its goal, in the metric asked
// for (two features, so l1 and l2 differ).
TEST_F(HostTest, PointMetricIsTheCandidateFitnessOfIet) {
  std::string config = read_file(write_config());
  const auto swap = [&config](const std::string& from, const std::string& to) {
    const auto at = config.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    config.replace(at, from.size(), to);
  };
  swap("model = \"model.txt\"\nscales = [0.1]\n", "model = \"model2.txt\"\nscales = [0.1, 0.1]\n");
  swap("plugin = \"testfeature\"\n", "plugin = \"testfeature\"\nnames = [\"reach\", \"first\"]\n");
  swap("plugin = \"teststrategy\"\ntc = 30\ntcf = 8\ntarget = 0.05\n", "plugin = \"iet\"\ntc = 60\ntcf = 20\n");
  dir_.write("toy.toml", config);
  const Eigen::Vector2d scales(0.1, 0.1);
  for (const PointMetric metric : {PointMetric::l1, PointMetric::l2}) {
    HostOptions options;
    options.overrides = {metric == PointMetric::l1 ? "action.point_metric=\"l1\"" : "action.point_metric=\"l2\""};
    Host h = Host::from_config(dir_.path() / "toy.toml", options);
    const RunReport r = h.run();
    ASSERT_EQ(r.steps.size(), 2u);
    int differs = 0;
    for (const StepRecord& step : r.steps) {
      const Eigen::VectorXd goal = h.model().goal(step.move.goal);
      ASSERT_EQ(step.move.predicted.size(), 2);
      EXPECT_NEAR(step.move.fitness, point_distance(step.move.predicted, goal, scales, metric), 1e-12);
      const PointMetric other = metric == PointMetric::l1 ? PointMetric::l2 : PointMetric::l1;
      if (std::abs(step.move.fitness - point_distance(step.move.predicted, goal, scales, other)) > 1e-9) ++differs;
    }
    EXPECT_GT(differs, 0);
  }
  HostOptions bad;
  bad.overrides = {"action.point_metric=\"l3\""};
  EXPECT_THAT(error_of([&] { Host::from_config(dir_.path() / "toy.toml", bad); }),
              AllOf(HasSubstr("action.point_metric"), HasSubstr("expected one of 'l2', 'l1', found \"l3\"")));
}

TEST_F(HostTest, RobotJointsMustBeKnown) {
  HostOptions options;
  options.overrides = {"robot.joints=[\"j1\", \"elbow\"]"};
  EXPECT_THAT(error_of([&] { Host::from_config(write_config(), options); }),
              AllOf(HasSubstr("joint 'elbow'"), HasSubstr("simulator joints: j1, j2, j3")));
}

TEST_F(HostTest, GeneBoundsNarrowToTheJointLimits) {
  EXPECT_TRUE(Host::from_config(write_config()).warnings().empty());
  HostOptions options;
  options.overrides = {"simulator.limit_rad=0.5"};  // +-28.6 deg: narrower than both genes
  Host h = Host::from_config(write_config(), options);
  ASSERT_EQ(h.warnings().size(), 2u);
  EXPECT_THAT(h.warnings()[0], AllOf(HasSubstr("toy.toml:"), HasSubstr("key 'genes'"), HasSubstr("joint 'j1'"),
                                     HasSubstr("clamped")));
  // Every executed joint stays inside the limits.
  for (const auto& step : h.run().steps)
    for (double q : step.move.joints_rad) EXPECT_LE(std::abs(q), 0.5 + 1e-12);
  const Outcome o = host("--config " + write_config().string() + " --check --set simulator.limit_rad=0.5");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("cgda-host: warning: "));
}

// ---- the command line ------------------------------------------------------

TEST_F(HostTest, CliReportOntoAFolderSaysSoAndLeavesIt) {
  // Checked before the run: a command-line error (exit 2), nothing ran.
  const fs::path folder = dir_.path() / "taken";
  fs::create_directories(folder);
  const Outcome o = host("--config " + write_config().string() + " --no-dds --report " + folder.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, AllOf(HasSubstr(folder.string() + ": cannot write the run report: it is a directory"),
                           Not(HasSubstr("Success"))));
  EXPECT_THAT(o.out, Not(HasSubstr("goal 1/")));
  EXPECT_TRUE(fs::is_directory(folder));
  // Into a folder that does not exist: the system's reason.
  const fs::path missing = dir_.path() / "no" / "r.json";
  const Outcome m = host("--config " + write_config().string() + " --no-dds --quiet --report " + missing.string());
  EXPECT_EQ(m.status, 2);
  EXPECT_THAT(m.err, AllOf(HasSubstr(missing.string() + ": cannot write the run report: its folder '" +
                                     missing.parent_path().string() + "': No such file or directory"),
                           Not(HasSubstr("Success"))));
  EXPECT_FALSE(fs::exists(missing.parent_path()));
}

TEST_F(HostTest, CliHelp) {
  const Outcome o = host("--help");
  EXPECT_EQ(o.status, 0);
  EXPECT_THAT(o.out, AllOf(HasSubstr("--config"), HasSubstr("--check"), HasSubstr("--list-plugins"),
                           HasSubstr("--set"), HasSubstr("--seed"), HasSubstr("--report"), HasSubstr("--quiet")));
}

TEST_F(HostTest, CliCheck) {
  const fs::path file = write_config();
  const Outcome o = host("--config " + file.string() + " --check");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, AllOf(HasSubstr(file.string() + ": ok"), HasSubstr("testfeature"), HasSubstr("1.2.3"),
                           HasSubstr("teststrategy"), HasSubstr("4 intermediate goals x 1 feature (reach)")));
}

TEST_F(HostTest, CliConfigErrorsExitTwo) {
  EXPECT_THAT(host("--check"), ::testing::Field(&Outcome::status, 2));
  Outcome o = host("--check");
  EXPECT_THAT(o.err, HasSubstr("cgda-host: error: --config FILE is required"));

  o = host("--config " + (dir_.path() / "missing.toml").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, AllOf(HasSubstr("cgda-host: error: "), HasSubstr("missing.toml: cannot read config file")));

  dir_.write("broken.toml", "[run]\nseed = = 1\n");
  o = host("--config " + (dir_.path() / "broken.toml").string() + " --check");
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, HasSubstr("broken.toml:2:"));

  o = host("--config " + write_config().string() + " --check --set optimizer.population=ten");
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, AllOf(HasSubstr("--set optimizer.population"), HasSubstr("found string \"ten\"")));

  o = host("--config " + write_config().string() + " --check --set novalue");
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, HasSubstr("expected KEY=VALUE"));

  o = host("--no-such-option");
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, HasSubstr("cgda-host: error: "));
}

TEST_F(HostTest, CliRunWritesReport) {
  const fs::path report = dir_.path() / "run.json";
  const Outcome o = host("--config " + write_config().string() + " --seed 11 --report " + report.string());
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, AllOf(HasSubstr("[teststrategy] goal 1/4"), HasSubstr("[teststrategy] done:")));
  EXPECT_THAT(read_file(report), AllOf(HasSubstr("\"seed\": 11"), HasSubstr("\"steps\": [")));
  const Outcome quiet = host("--config " + write_config().string() + " --quiet");
  EXPECT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.out, "");
}

TEST_F(HostTest, CliRunFailureExitsOne) {
  const Outcome o = host("--config " + write_config({}, "fail_after = 1\n").string());
  EXPECT_EQ(o.status, 1);
  EXPECT_THAT(o.out, HasSubstr("goal 1/4"));
  EXPECT_THAT(o.err, HasSubstr("cgda-host: error: testrobot: motor execution 2 failed"));
}

// A run that fails after it started still writes its report: incomplete,
// the error in it, the step done before the failure.
TEST_F(HostTest, CliRunFailureWritesTheIncompleteReport) {
  const fs::path report = dir_.path() / "failed.json";
  const fs::path log = dir_.path() / "failed.jsonl";
  const Outcome o = host("--config " + write_config({}, "fail_after = 1\n").string() + " --no-dds --report " +
                         report.string() + " --log " + log.string());
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_THAT(o.out, AllOf(HasSubstr("[teststrategy] failed: 1 motor executions"), HasSubstr("(incomplete)")));
  const std::string json = read_file(report);
  EXPECT_THAT(json, AllOf(HasSubstr("\"complete\": false"),
                          HasSubstr("\"error\": \"testrobot: motor execution 2 failed (fail_after = 1)\""),
                          HasSubstr("\"goal\": 0")));
  EXPECT_THAT(read_file(log), AllOf(HasSubstr("\"step\": 1,"), Not(HasSubstr("\"step\": 2,"))));
}

// request_stop() before run(): no motor execution, an incomplete report
// saying why; a complete run says it is complete.
TEST_F(HostTest, AStopAskedForBeforeTheRunStopsItBeforeTheFirstMove) {
  Host complete = Host::from_config(write_config());
  EXPECT_TRUE(complete.run().complete);
  EXPECT_EQ(complete.report().error, "");
  Host host = Host::from_config(write_config());
  host.request_stop("the test");
  host.request_stop("a second time");  // the first reason stays
  EXPECT_TRUE(host.stop_requested());
  EXPECT_EQ(error_of([&] { host.run(); }), "stopped by the test");
  EXPECT_FALSE(host.report().complete);
  EXPECT_EQ(host.report().error, "stopped by the test");
  EXPECT_TRUE(host.report().steps.empty());
  EXPECT_THAT(to_json(host.report()), AllOf(HasSubstr("\"complete\": false"), HasSubstr("\"steps\": []")));
}

TEST_F(HostTest, CliListPlugins) {
  const Outcome o = host("--list-plugins", "CGDA_PLUGIN_PATH=" + kTestPlugins.string());
  EXPECT_EQ(o.status, 0);
  EXPECT_THAT(o.out, AllOf(HasSubstr("feature"), HasSubstr("testfeature"), HasSubstr("1.2.3"),
                           HasSubstr((kTestPlugins / "libcgda_plugin_testfeature.so").string())));
  EXPECT_THAT(o.err, AllOf(HasSubstr("rejected"), HasSubstr("libcgda_plugin_badabi.so"), HasSubstr("ABI version 999")));
}

TEST_F(HostTest, CliDescribe) {
  const std::string env = "CGDA_PLUGIN_PATH=" + kTestPlugins.string();
  Outcome o = host("--describe teststrategy", env);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, AllOf(HasSubstr("strategy teststrategy 0.1.0"),
                           HasSubstr("library  " + (kTestPlugins / "libcgda_plugin_teststrategy.so").string()),
                           HasSubstr("summary  Goal by goal"), HasSubstr("[strategy] (its own keys also in "
                                                                          "[strategy.teststrategy])")));
  EXPECT_THAT(o.out, testing::ContainsRegex("tc +integer +20 +most generations per goal"));
  EXPECT_THAT(o.out, testing::ContainsRegex("target +number +0 +stop evolving"));
  o = host("--describe testfeature", env);
  EXPECT_THAT(o.out, AllOf(HasSubstr("feature testfeature 1.2.3"), HasSubstr("gives    reach|first (the `names` key)"),
                           HasSubstr("a [[features]] table")));
  o = host("--describe testsimulator --markdown", env);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, AllOf(HasSubstr("| key | type | default | unit | meaning |"),
                           HasSubstr("| `limit_rad` | `number` | `3.141592653589793` | rad | every joint within")));
  o = host("--describe testsimulatr", env);
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, AllOf(HasSubstr("--describe testsimulatr: no plugin named 'testsimulatr'"),
                           HasSubstr("testsimulator")));
  o = host("--describe badabi", env);
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, AllOf(HasSubstr("rejected"), HasSubstr("ABI version 999")));
}

// The same words as a library piece (cgda/host_text.h), on the loader's
// own find: every line in place, not only a substring of the process's
// output.
TEST_F(HostTest, TheDescriptionAndTheCheckAreTextOfTheLibrary) {
  const PluginLoader loader({kTestPlugins});
  const FoundPlugin simulator = loader.find(PluginKind::simulator, "testsimulator");
  const std::string text = describe_text(simulator);
  EXPECT_THAT(text, testing::StartsWith("simulator testsimulator "));
  EXPECT_THAT(text, AllOf(HasSubstr("\n  library  " + simulator.library.string() + "\n"),
                          HasSubstr("\n  table    [simulator] (its own keys also in [simulator.testsimulator])\n"),
                          HasSubstr("\n  keys:\n    key ")));
  // One key line per declared key, aligned under the header.
  const std::string markdown = describe_markdown(simulator);
  EXPECT_THAT(markdown, testing::StartsWith("| key | type | default | unit | meaning |\n| --- | --- | --- | --- | --- |\n"));
  EXPECT_EQ(std::count(markdown.begin(), markdown.end(), '\n'),
            static_cast<long>(simulator.description.keys.size()) + 2);
  EXPECT_EQ(plugin_table_text(PluginKind::feature, "x"), "a [[features]] table");
  const std::string list = plugin_list_text({simulator});
  EXPECT_THAT(list, testing::MatchesRegex("simulator +testsimulator .*libcgda_plugin_testsimulator\\.so  .*\n"));

  const Host h = Host::from_config(write_config());
  const std::string check = check_text("toy.toml", h);
  EXPECT_THAT(check, testing::StartsWith("toy.toml: ok\n  action     reach: 4 intermediate goals x 1 feature (reach), "));
  EXPECT_THAT(check, AllOf(HasSubstr("\n  strategy   teststrategy "), HasSubstr("\n  seed       7\n"),
                           HasSubstr("\n  threads    1 evaluating a generation's candidates  [optimizer]\n"),
                           HasSubstr("\n  mind       reach ")));
  EXPECT_EQ(std::count(check.begin(), check.end(), '\n'),
            static_cast<long>(2 + h.loaded().size() + h.feature_paths().size() + 2));
}

// The simulator's state serves a feature in the mind only where it agrees
// with the plugin in every probe state. A plugin that disagrees only away
// from the initial state and the middle of the gene box (the first joint
// beyond 35 deg of j1's [-30, 60]) is caught by a later probe move, said,
// and serves the mind itself; one that always agrees is left to the state.
TEST_F(HostTest, AFeatureThatDisagreesAwayFromTheProbedStartIsNeverServedSilently) {
  HostOptions wrong;
  wrong.overrides = {"features[0].wrong_beyond_deg=35"};
  const Host h = Host::from_config(write_config(), wrong);
  ASSERT_EQ(h.feature_paths().size(), 1u);
  EXPECT_FALSE(h.feature_paths()[0].mind_by_simulator);
  std::string said;
  for (const auto& w : h.warnings()) said += w + "\n";
  EXPECT_THAT(said, AllOf(HasSubstr("'reach' is"), HasSubstr("after probe move 4 of 7"),
                          HasSubstr("the plugin serves the mind")));
  HostOptions right;
  right.overrides = {"features[0].wrong_beyond_deg=100"};
  const Host agreed = Host::from_config(write_config(), right);
  EXPECT_TRUE(agreed.feature_paths()[0].mind_by_simulator);
  for (const auto& w : agreed.warnings()) EXPECT_THAT(w, ::testing::Not(HasSubstr("'reach' is")));
}

TEST_F(HostTest, PluginTablesAreCheckedAgainstTheDeclarations) {
  // A key the test strategy does not declare: the error names the key and
  // the strategy's keys, before the plugin is made.
  EXPECT_THAT(error_of([&] { Host::from_config(write_config("[strategy.teststrategy]\ntcc = 3\n")); }),
              AllOf(HasSubstr("key 'strategy.teststrategy.tcc': strategy 'teststrategy' takes no key 'tcc'"),
                    HasSubstr("did you mean 'tc'?"), HasSubstr("its keys: tc, tcf, target")));
  // Its own sub-table is merged with [strategy]; a key in both is said
  // twice, an error naming both; the --set of one copy wins.
  EXPECT_THAT(error_of([&] { Host::from_config(write_config("[strategy.teststrategy]\ntc = 0\n")); }),
              AllOf(HasSubstr("key 'strategy.tc': also given as 'strategy.teststrategy.tc'"),
                    HasSubstr("key 'strategy.teststrategy.tc')")));
  HostOptions options;
  options.overrides = {"strategy.teststrategy.tc=0"};
  Host h = Host::from_config(write_config(), options);
  EXPECT_EQ(h.run().evaluations, 4 * 6);  // tc = 0: only each goal's initial population
}


// ---- the real run configs --------------------------------------------------

class RealConfigTest : public HostTest, public ::testing::WithParamInterface<const char*> {};

// --check on every shipped run config that needs no robot side, with the
// real plugins. Skipped (naming what is missing) only while a plugin library
// is not built.
TEST_P(RealConfigTest, CheckPasses) {
  const fs::path file = fs::path(CGDA_SOURCE_DIR) / "configs" / GetParam();
  std::vector<std::string> needed = {"simbody", "simulated", "sst", "de", "oet", "painted_area"};
  if (std::string(GetParam()).starts_with("iron")) needed = {"simbody", "simulated", "sst", "oet", "ee_position", "wrench_axis"};
  if (std::string(GetParam()) == "reach.toml") needed = {"simbody", "simulated", "sst", "oet", "ee_position"};
  std::string missing;
  for (const auto& name : needed)
    if (!fs::exists(fs::path(CGDA_PLUGIN_DIR) / ("libcgda_plugin_" + name + ".so"))) missing += " " + name;
  if (!missing.empty()) GTEST_SKIP() << "plugins not built yet:" << missing;
  const Outcome o = host("--config " + file.string() + " --check");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr(file.string() + ": ok"));
  EXPECT_EQ(o.err, "") << "a shipped config runs without warnings";
}

// Switching the plugin of a shipped config from the command line keeps it
// valid (the other plugins' sub-tables are left alone); a key of one
// strategy set in [strategy] while running another is an error.
TEST_F(HostTest, ShippedConfigsSwitchPlugins) {
  for (const char* name : {"simbody", "simulated", "sst", "de", "iet", "fte", "oet", "painted_area"})
    if (!fs::exists(fs::path(CGDA_PLUGIN_DIR) / (std::string("libcgda_plugin_") + name + ".so")))
      GTEST_SKIP() << "plugin not built yet: " << name;
  const std::string paint = (fs::path(CGDA_SOURCE_DIR) / "configs" / "paint.toml").string();
  Outcome o = host("--config " + paint + " --check --set strategy.plugin=iet --set optimizer.plugin=de");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, AllOf(HasSubstr("strategy   iet"), HasSubstr("optimizer  de")));
  o = host("--config " + paint + " --check --set strategy.plugin=iet --set strategy.window=2");
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, AllOf(HasSubstr("--set strategy.window: strategy 'iet' takes no key 'window'"),
                           HasSubstr("strategy 'oet' takes it: put it in [strategy.oet]")));
  o = host("--config " + paint + " --check --set strategy.oet.otc=10");
  EXPECT_EQ(o.status, 0) << o.err;
}

INSTANTIATE_TEST_SUITE_P(Configs, RealConfigTest,
                         ::testing::Values("paint.toml", "iron.toml", "paint-intervention.toml", "paint-misplaced.toml",
                                           "paint-de.toml", "reach.toml", "paint-paper.toml",
                                           "iron-paper.toml"),
                         [](const auto& param_info) {
                           std::string name = fs::path(param_info.param).stem().string();
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// One RIT for every tool: the mean and median of the planning gaps only (the
// steps that spent evaluations), computed by hand here.
TEST(RitStats, MeanAndMedianOfThePlanningGapsOnly) {
  RunReport r;
  auto add = [&r](long evaluations, double rit) {
    StepRecord s;
    s.move.evaluations = evaluations;
    s.rit_s = rit;
    r.steps.push_back(s);
  };
  EXPECT_EQ(rit_stats(r).gaps, 0);
  EXPECT_EQ(rit_stats(r).mean_s, 0.0);
  add(100, 4.0);  // an offline plan
  add(0, 0.001);  // executing the plan: no planning, not a gap
  add(10, 0.002);
  add(10, 0.003);
  add(0, 0.5);
  const RitStats s = rit_stats(r);
  EXPECT_EQ(s.gaps, 3);
  EXPECT_DOUBLE_EQ(s.mean_s, (4.0 + 0.002 + 0.003) / 3);
  EXPECT_DOUBLE_EQ(s.median_s, 0.003);
  add(10, 0.004);
  EXPECT_DOUBLE_EQ(rit_stats(r).median_s, (0.003 + 0.004) / 2);
}

}  // namespace
}  // namespace cgda
