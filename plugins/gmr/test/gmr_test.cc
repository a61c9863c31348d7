// The geometric baseline: GMR reproduces known means, IK reaches what
// forward kinematics says is reachable, paint-gmr's path meets the wall,
// iron-gmr runs, and bad keys name the file, line and key.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/host.h"
#include "cgda/kinematics.h"
#include "geometric_imitation.h"
#include "gmr.h"
#include "inverse_kinematics.h"
#include "world_robot.h"

namespace cgda::gmr {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";
const fs::path kData = fs::path(CGDA_SHARED_DIR) / "datasets" / "icra2018";

// Two Gaussians in (t, x, y, z) with known means, 400 samples each.
Eigen::MatrixXd two_gaussians(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::MatrixXd s(800, 4);
  for (int r = 0; r < 800; ++r) {
    const Eigen::Vector4d& mean = r < 400 ? a : b;
    // Time spread 0.05, positions 0.02, and x correlated with time in the
    // first (a slope the regression must follow), not in the second.
    const double dt = 0.05 * noise(rng);
    s(r, 0) = mean(0) + dt;
    s(r, 1) = mean(1) + (r < 400 ? 2.0 * dt : 0.0) + 0.02 * noise(rng);
    s(r, 2) = mean(2) + 0.02 * noise(rng);
    s(r, 3) = mean(3) + 0.02 * noise(rng);
  }
  return s;
}

TEST(Regression, ReproducesTheMeansOfTwoKnownGaussians) {
  const Eigen::Vector4d a(0.25, 1.0, 2.0, 3.0), b(0.75, -1.0, 0.5, 5.0);
  const Mixture m = Mixture::fit(two_gaussians(a, b), 2);
  ASSERT_EQ(m.components().size(), 2u);
  EXPECT_EQ(m.dimensions(), 3);
  // Each component's mean is one of the known ones (time slices start them in order).
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector4d& want = i == 0 ? a : b;
    EXPECT_LT((m.components()[static_cast<std::size_t>(i)].mean - want).norm(), 0.02) << "component " << i;
    EXPECT_NEAR(m.components()[static_cast<std::size_t>(i)].weight, 0.5, 0.01);
  }
  // At each mean's time the regression gives its position; between them,
  // the slope of the first: x(t) = 1 + 2 (t - 0.25) near t = 0.25.
  EXPECT_LT((m.regress(0.25) - a.tail(3)).norm(), 0.02);
  EXPECT_LT((m.regress(0.75) - b.tail(3)).norm(), 0.02);
  EXPECT_NEAR(m.regress(0.30)(0), 1.1, 0.02);
  // Halfway, five time deviations from both, a blend of the two: each
  // coordinate between the components' conditional means there.
  const Eigen::Vector3d mid = m.regress(0.5);
  EXPECT_GT(mid(0), -1.05);
  EXPECT_LT(mid(0), 1.55);
  EXPECT_GT(mid(2), 2.95);
  EXPECT_LT(mid(2), 5.05);
  // Deterministic: no random start.
  EXPECT_EQ(Mixture::fit(two_gaussians(a, b), 2).regress(0.4), m.regress(0.4));
}

TEST(Regression, ResamplesOverNormalisedTime) {
  const std::vector<double> t = {10, 11, 13, 14};
  Eigen::MatrixXd v(4, 1);
  v << 0, 1, 3, 4;  // x = t - 10
  const Eigen::MatrixXd r = resample(t, v, 5);
  ASSERT_EQ(r.rows(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(r(i, 0), i / 4.0);
    EXPECT_NEAR(r(i, 1), i, 1e-12);
  }
  EXPECT_THROW(resample(t, v, 1), Error);
  EXPECT_THROW(Mixture::fit(Eigen::MatrixXd::Zero(3, 4), 7), Error);
}

// The brush tip of worlds/paint.toml on the genes of configs/paint.toml.
struct Paint {
  RobotModel model = RobotModel::load(kConfigs / "teo" / "teo.urdf");
  GeneMap genes;
  KinematicChain chain;
  Paint() {
    const sim::WorldRobot world = sim::WorldRobot::load(kConfigs / "worlds" / "paint.toml");
    chain = model.chain(world.tool.link, world.tool.offset);
    const Config c = Config::parse(
        "joints = [\n"
        "  { joint = \"r_shoulder_pitch\", sign = -1.0, offset_deg = 0.0, lower_deg = -15.0, upper_deg = 100.0 },\n"
        "  { joint = \"r_shoulder_roll\", sign = -1.0, offset_deg = 0.0, lower_deg = -15.0, upper_deg = 100.0 },\n"
        "  { joint = \"r_elbow_pitch\", sign = 1.0, offset_deg = 0.0, lower_deg = -15.0, upper_deg = 100.0 },\n"
        "]\nhold_deg = { r_shoulder_yaw = 30.0, r_wrist_yaw = 45.0 }\n",
        "genes.toml");
    genes = GeneMap(c, model.joint_names());
    genes.clamp_to(model.joint_limits());
  }
};

TEST(InverseKinematics, ReachesReachablePointsWithinTolerance) {
  Paint p;
  const InverseKinematics ik(p.chain, p.genes, p.model.joint_names(), IkOptions{});
  const Bounds b = p.genes.bounds();
  std::mt19937 rng(3);
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // A point forward kinematics reaches with genes inside their bounds ...
    Eigen::VectorXd g(3), start(3);
    for (int i = 0; i < 3; ++i) {
      std::uniform_real_distribution<double> u(b.lower(i), b.upper(i));
      g(i) = u(rng);
      // ... from a start 5-15 deg away from it on every gene (as one path
      // point follows the previous).
      std::uniform_real_distribution<double> d(5.0, 15.0);
      start(i) = std::clamp(g(i) + (rng() % 2 ? d(rng) : -d(rng)), b.lower(i), b.upper(i));
    }
    const Eigen::Vector3d target = ik.position(g);
    const IkSolution s = ik.solve(target, start);
    // What IK reports is what forward kinematics of its genes gives.
    EXPECT_LT((ik.position(s.genes_deg) - s.reached).norm(), 1e-12);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(s.genes_deg(i), b.lower(i));
      EXPECT_LE(s.genes_deg(i), b.upper(i));
    }
    if ((ik.position(s.genes_deg) - target).norm() <= 1e-3) ++solved;
  }
  // Damped least squares from a nearby start: every reachable point (a
  // joint bound in the way can stall one; none does here).
  EXPECT_EQ(solved, 40);
  // An unreachable point (2 m away) ends at the nearest it gets, reported.
  const IkSolution far = ik.solve(Eigen::Vector3d(2.0, -0.3, 0.3), Eigen::VectorXd::Zero(3));
  EXPECT_GT(far.error_m, 1.0);
  EXPECT_NEAR((ik.position(far.genes_deg) - Eigen::Vector3d(2.0, -0.3, 0.3)).norm(), far.error_m, 1e-12);
}

Host host(const std::string& config, std::uint64_t seed, std::vector<std::string> overrides = {}) {
  HostOptions options;
  options.seed = seed;
  overrides.push_back("strategy.gmr.data_dir=\"" + kData.string() + "\"");
  options.overrides = std::move(overrides);
  return Host::from_config(kConfigs / config, options);
}

RunReport run(const std::string& config, std::uint64_t seed, std::vector<std::string> overrides = {}) {
  return host(config, seed, std::move(overrides)).run();
}

TEST(PaintGmr, ThePathMeetsTheWallAndEverySeedGivesTheSameRun) {
  // Its folder made as needed (out/ on a fresh clone).
  const fs::path plot = fs::path(CGDA_BINARY_DIR) / "gmr_test_plots" / "paint.png";
  fs::remove_all(plot.parent_path());
  const auto a = run("paint-gmr.toml", 1, {"strategy.gmr.plot=\"" + plot.string() + "\""});
  EXPECT_EQ(a.strategy, "gmr");
  const FinalFeature* painted = a.final_feature("painted_percent");
  ASSERT_NE(painted, nullptr);
  EXPECT_GT(painted->value, 0.0);   // the path meets the wall ...
  EXPECT_LT(painted->value, 60.0);  // ... and, averaged, paints far less than the demonstrations (the paper: 43.75)
  EXPECT_EQ(a.steps.size(), 52u);   // `moves`
  // The host's verdict (5 %): the path's geometry is the demonstrations',
  // their effect is not: at most 6 of 13 goals of painted %, where the old
  // count ("every goal executed") said 13 of 13.
  EXPECT_LE(a.goals_reached, 6);
  ASSERT_EQ(a.goals.size(), 13u);
  EXPECT_FALSE(a.goals[12].reached);  // X_13, 96.6 % painted
  long evaluations = 0;
  for (const auto& step : a.steps) evaluations += step.move.evaluations;
  EXPECT_EQ(evaluations, a.evaluations);
  EXPECT_GT(a.evaluations, 0);
  EXPECT_TRUE(fs::exists(plot));
  // And the SVG beside it, a vector figure with its text.
  const fs::path svg = fs::path(plot).replace_extension(".svg");
  ASSERT_TRUE(fs::exists(svg));
  std::ifstream svg_in(svg);
  const std::string svg_text((std::istreambuf_iterator<char>(svg_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg_text.find("<svg"), std::string::npos);
  EXPECT_NE(svg_text.find("GMR path"), std::string::npos);
  // No random number is drawn: another seed, the same run.
  const auto b = run("paint-gmr.toml", 2, {"strategy.gmr.plot=\"" + plot.string() + "\""});
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) EXPECT_EQ(a.steps[i].move.joints_rad, b.steps[i].move.joints_rad);
  EXPECT_EQ(b.final_feature("painted_percent")->value, painted->value);
}

TEST(IronGmr, FollowsTheDemonstratedPath) {
  const fs::path plot = fs::path(CGDA_BINARY_DIR) / "gmr_test_iron.png";
  Host h = host("iron-gmr.toml", 1, {"strategy.gmr.plot=\"" + plot.string() + "\""});
  const auto r = h.run();
  const Eigen::MatrixXd& goals = h.model().goals;
  EXPECT_EQ(r.strategy, "gmr");
  EXPECT_EQ(r.steps.size(), 9u);  // moves = 0: one per goal
  // Geometrically close (below), yet the press is not reproduced: the
  // host's verdict (3 cm, 10 N) does not count the pressing goal X_6
  // (-30 N), which the old count ("every goal executed") did.
  ASSERT_EQ(r.goals.size(), 9u);
  EXPECT_FALSE(r.goals[5].reached) << "fz error " << r.goals[5].error.transpose();
  // Geometrically close: every move's TCP within IK's 1 mm of the GMR path
  // (Move::fitness is the residual) and within 5 cm of its goal's x y z
  // (the path's point at the end of the goal's interval, the goal the mean
  // over it).
  for (const auto& step : r.steps) {
    EXPECT_LE(step.move.fitness, 1e-3) << "goal " << step.move.goal;
    const Eigen::Vector3d goal(goals(step.move.goal, 0), goals(step.move.goal, 1), goals(step.move.goal, 2));
    EXPECT_LT((step.features.head(3) - goal).norm(), 0.05) << "goal " << step.move.goal;
  }
}

TEST(GmrConfigs, TheOtherStrategiesRunAsOnTheBaseConfig) {
  // cgda-experiment --strategies gmr,fte,iet,oet on paint-gmr.toml and
  // iron-gmr.toml: OET (and its options) as on paint.toml and iron.toml.
  for (const std::string action : {"paint", "iron"}) {
    HostOptions options;
    options.seed = 2;
    const auto base = Host::from_config(kConfigs / (action + ".toml"), options).run();
    const auto gmr = run(action + "-gmr.toml", 2, {"strategy.plugin=oet"});
    EXPECT_EQ(gmr.strategy, "oet");
    ASSERT_EQ(gmr.steps.size(), base.steps.size()) << action;
    for (std::size_t i = 0; i < base.steps.size(); ++i)
      EXPECT_EQ(gmr.steps[i].move.joints_rad, base.steps[i].move.joints_rad) << action << " step " << i;
  }
}

// The constructor on a table as a config file would hold it.
GeometricImitation make(const std::string& toml) {
  return GeometricImitation(Config::parse(toml, (kConfigs / "strategy.toml").string()));
}

std::string base() {
  return "sources = [\"paint/teo/leftArm/*.csv:2,3,4\"]\n"
         "data_dir = \"" + kData.string() + "\"\n"
         "model = \"teo/teo.urdf\"\n"
         "world = \"worlds/paint.toml\"\n";
}

void expect_error(const std::string& toml, const std::string& where, const std::string& key) {
  try {
    make(toml);
    ADD_FAILURE() << "no error for:\n" << toml;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(where)) << toml;
    EXPECT_THAT(e.what(), HasSubstr("'" + key + "'")) << toml;
  }
}

TEST(GmrKeys, BadValuesNameFileLineAndKey) {
  EXPECT_NO_THROW(make(base()));
  expect_error(base() + "K = 0\n", "strategy.toml:5", "K");
  expect_error(base() + "T = 1\n", "strategy.toml:5", "T");
  expect_error(base() + "moves = -2\n", "strategy.toml:5", "moves");
  expect_error(base() + "align = \"floor\"\n", "strategy.toml:5", "align");
  expect_error(base() + "wall_x_m = 0.59\n", "strategy.toml:5", "wall_x_m");  // only with align = "wall"
  expect_error(base() + "align = \"wall\"\nwall_x_m = 0.59\nwall_y_m = [0.01, -0.71]\n", "strategy.toml:7",
               "wall_y_m");
  expect_error("sources = [\"paint/teo/leftArm/*.csv:2,3\"]\nmodel = \"teo/teo.urdf\"\n", "strategy.toml:1",
               "sources");
  expect_error("sources = [\"nowhere/*.csv:2,3,4\"]\ndata_dir = \"" + kData.string() + "\"\n", "strategy.toml:1",
               "sources");
}

TEST(GmrKeys, AnUndeclaredKeyInTheConfigNamesFileLineAndKey) {
  const fs::path dir = fs::path(CGDA_BINARY_DIR) / "gmr_test_configs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(kConfigs, dir, fs::copy_options::recursive);
  {
    std::ofstream out(dir / "bad-gmr.toml");
    out << "extends = \"paint-gmr.toml\"\n\n[strategy.gmr]\nmovez = 10\n";
  }
  try {
    Host::from_config(dir / "bad-gmr.toml", {});
    ADD_FAILURE() << "no error for movez";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad-gmr.toml:4"));
    EXPECT_THAT(e.what(), HasSubstr("movez"));
    EXPECT_THAT(e.what(), HasSubstr("moves"));  // did you mean
  }
}

TEST(GmrKeys, DescribesEveryKeyItReads) {
  const PluginDescription d = GeometricImitation::describe();
  for (const char* key : {"sources", "data_dir", "K", "T", "moves", "model", "world", "mirror_y", "align",
                          "painted_source", "wall_x_m", "wall_y_m", "wall_z_m", "depth_m", "ik_tolerance_m",
                          "ik_max_iterations", "ik_damping", "plot", "tc", "tcf", "target_fitness"})
    EXPECT_NE(find_key(d, key), nullptr) << key;
}

}  // namespace
}  // namespace cgda::gmr
