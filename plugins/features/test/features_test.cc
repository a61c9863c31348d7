// Tests of the feature plugins: the camera + painted_area path against the
// simulator's own painted cells (with noise and a misplaced camera),
// ee_position and wrench_axis against the simulator's fast path, errors, and
// loading through the plugin loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "ee_position.h"
#include "painted_area.h"
#include "simbody_simulator.h"
#include "wrench_axis.h"

namespace cgda::features {
namespace {

constexpr double kDeg = M_PI / 180.0;
const std::filesystem::path kConfigs = std::filesystem::path(CGDA_SOURCE_DIR) / "configs";
const std::filesystem::path kUrdf = kConfigs / "teo/teo.urdf";
const std::filesystem::path kPaint = kConfigs / "worlds/paint.toml";
const std::filesystem::path kIron = kConfigs / "worlds/iron.toml";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no cgda::Error thrown)";
}

Config config(const std::string& text) { return Config::parse(text, (kConfigs / "features.toml").string()); }

// The simulator's own painted_percent (its fast path).
double painted_percent(const sim::SimbodySimulator& sim) {
  const auto names = sim.feature_names();
  std::vector<double> f(names.size());
  sim.features(f);
  return f[static_cast<std::size_t>(std::find(names.begin(), names.end(), "painted_percent") - names.begin())];
}

// Random painted cells, then the camera image, then painted_area.
void expect_camera_path_agrees(sim::SimbodySimulator& sim, std::uint32_t seed) {
  const PaintedArea feature(PaintedAreaOptions{});
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 12; ++trial) {
    sim.reset();
    std::string cells;
    const double p = trial / 11.0;  // from a clean to a fully painted wall
    for (int c = 0; c < 64; ++c)
      if (std::bernoulli_distribution(p)(rng)) cells += (cells.empty() ? "" : ", ") + std::to_string(c);
    sim.intervene("paint_cells", Config::parse("cells = [" + cells + "]", "test"));
    const double painted = painted_percent(sim);
    const SensorData seen = sim.sense_sensors();
    double percent = -1;
    WorldEstimate world;
    feature.extract(seen, std::span<double>(&percent, 1), world);
    EXPECT_DOUBLE_EQ(percent, painted) << "trial " << trial;
    // Working on the wall's region alone sees what the whole frame shows.
    EXPECT_EQ(feature.painted_cells(*seen.image), feature.painted_cells(*seen.image, /*whole_frame=*/true))
        << "trial " << trial;
    ASSERT_EQ(world["painted_cells"].size(), 64u);
    const auto wall = sim.object_state("wall");
    for (int c = 0; c < 64; ++c)
      EXPECT_EQ(world["painted_cells"][c] > 0.5, wall[static_cast<std::size_t>(c)] > 0.5)
          << "trial " << trial << " cell " << c;
  }
}

TEST(PaintedArea, CameraImageGivesTheSimulatorsPaintedPercent) {
  sim::SimbodySimulator sim(kUrdf, kPaint);  // noise_sigma = 12 in the world
  expect_camera_path_agrees(sim, 1);
}

std::filesystem::path camera_variant(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(kPaint);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), to);
  const auto dir = std::filesystem::temp_directory_path() / "cgda_features_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(PaintedArea, RobustToHeavierNoiseAndAMisplacedCamera) {
  const auto noisy = camera_variant("noisy.toml", "noise_sigma = 12.0", "noise_sigma = 30.0");
  sim::SimbodySimulator a(kUrdf, noisy);
  expect_camera_path_agrees(a, 2);
  // Mounted 4 degrees off in yaw and pitch and 3 in roll, and a bigger image.
  const auto off = camera_variant("off.toml", "mounting_error_rpy_deg = [0.0, 0.0, 0.0]",
                                  "mounting_error_rpy_deg = [3.0, -4.0, 4.0]\n");
  sim::SimbodySimulator b(kUrdf, off);
  expect_camera_path_agrees(b, 3);
  const auto big = camera_variant("big.toml", "width = 320\nheight = 240", "width = 640\nheight = 480");
  sim::SimbodySimulator c(kUrdf, big);
  expect_camera_path_agrees(c, 4);
}

TEST(PaintedArea, AfterRealBrushStrokes) {
  sim::SimbodySimulator sim(kUrdf, kPaint);
  std::vector<double> q = sim.joint_positions();
  q[2] = -30 * kDeg, q[3] = -5 * kDeg, q[5] = 60 * kDeg;
  sim.move(q);
  q[3] = -65 * kDeg;
  sim.move(q);
  const double painted = painted_percent(sim);
  EXPECT_GT(painted, 5.0);
  double percent = 0;
  WorldEstimate world;
  PaintedArea(PaintedAreaOptions{}).extract(sim.sense_sensors(), std::span<double>(&percent, 1), world);
  EXPECT_DOUBLE_EQ(percent, painted);
  // The estimate syncs a fresh mental simulator to the same wall.
  sim::SimbodySimulator mind(kUrdf, kPaint);
  SensorData perceived;
  perceived.world = world;
  mind.sync(perceived);
  EXPECT_DOUBLE_EQ(painted_percent(mind), painted);
}

TEST(PaintedArea, ErrorsWithoutAWall) {
  const PaintedArea feature(config("rows = 8\ncols = 8"));
  WorldEstimate world;
  double out = 0;
  EXPECT_NE(error_of([&] { feature.extract(SensorData{}, std::span<double>(&out, 1), world); }).find("no camera image"),
            std::string::npos);
  SensorData dark;
  dark.image = Image{64, 48, std::vector<std::uint8_t>(64 * 48 * 3, 20)};
  EXPECT_NE(error_of([&] { feature.extract(dark, std::span<double>(&out, 1), world); }).find("no wall"),
            std::string::npos);
  EXPECT_NE(error_of([] { PaintedArea p(Config::parse("rows = 0", "f.toml")); }).find("rows"), std::string::npos);
}

TEST(EndEffectorPosition, AgreesWithTheSimulatorsFastPath) {
  for (const auto& world : {kPaint, kIron}) {
    sim::SimbodySimulator sim(kUrdf, world, false);
    const EndEffectorPosition feature(config("model = \"teo/teo.urdf\"\nworld = \"" + world.string() + "\""));
    EXPECT_EQ(feature.names(), (std::vector<std::string>{"ee_x", "ee_y", "ee_z"}));
    const auto names = sim.feature_names();
    const auto ix = std::find(names.begin(), names.end(), "ee_x") - names.begin();
    const auto limits = sim.joint_limits();
    std::mt19937 rng(5);
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> q(limits.size());
      for (std::size_t i = 0; i < q.size(); ++i)
        q[i] = std::uniform_real_distribution<double>(limits[i].first, limits[i].second)(rng);
      sim.move(q);
      std::vector<double> state(names.size());
      sim.features(state);
      double ee[3];
      WorldEstimate w;
      feature.extract(sim.sense_sensors(), ee, w);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(ee[k], state[static_cast<std::size_t>(ix + k)], 1e-12);
    }
  }
}

TEST(EndEffectorPosition, ExplicitToolFrameAndErrors) {
  const EndEffectorPosition wrist(config("model = \"teo/teo.urdf\"\nlink = \"r_wrist_pitch_link\"\nxyz = [0, 0, 0]\n"
                                         "root_offset_xyz = [0, 0, 1]"));
  SensorData d;
  d.joint_names = {"waist_yaw", "waist_pitch", "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                   "r_elbow_pitch", "r_wrist_yaw", "r_wrist_pitch"};
  d.joint_positions.assign(8, 0.0);
  double ee[3];
  WorldEstimate w;
  wrist.extract(d, ee, w);
  // Arm hanging: wrist under the shoulder by the upper arm and forearm.
  EXPECT_NEAR(ee[0], 0.0, 1e-12);
  EXPECT_NEAR(ee[1], -0.34692, 1e-12);
  EXPECT_NEAR(ee[2], 1.0 + 0.1932 + 0.305 - 0.32901 - 0.202, 1e-12);
  d.joint_names.pop_back();
  d.joint_positions.pop_back();
  EXPECT_NE(error_of([&] { wrist.extract(d, ee, w); }).find("no position for joint 'r_wrist_pitch'"),
            std::string::npos);
  EXPECT_NE(error_of([] { EndEffectorPosition e(config("model = \"teo/teo.urdf\"\nlink = \"r_hand\"")); })
                .find("link 'r_hand' is not in the robot model"),
            std::string::npos);
  EXPECT_NE(error_of([] { EndEffectorPosition e(config("model = \"teo/teo.urdf\"")); }).find("link"),
            std::string::npos);
}

// A wipe along x at a height reports x and z only, in the order asked, with
// names that follow the axes unless given; the same point as all three.
TEST(EndEffectorPosition, AxesKeepTheCoordinatesAskedFor) {
  const std::string wrist = "model = \"teo/teo.urdf\"\nlink = \"r_wrist_pitch_link\"\nroot_offset_xyz = [0, 0, 1]\n";
  const EndEffectorPosition all(config(wrist));
  const EndEffectorPosition zx(config(wrist + "axes = [\"z\", \"x\"]"));
  EXPECT_EQ(zx.names(), (std::vector<std::string>{"ee_z", "ee_x"}));
  const EndEffectorPosition named(config(wrist + "axes = [\"y\"]\nnames = [\"side\"]"));
  EXPECT_EQ(named.names(), (std::vector<std::string>{"side"}));
  SensorData d;
  d.joint_names = {"waist_yaw", "waist_pitch", "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                   "r_elbow_pitch", "r_wrist_yaw", "r_wrist_pitch"};
  d.joint_positions = {0.1, 0.05, -0.4, 0.2, 0.3, -0.6, 0.2, 0.1};
  double xyz[3], two[2], one[1];
  WorldEstimate w;
  all.extract(d, xyz, w);
  zx.extract(d, two, w);
  named.extract(d, one, w);
  EXPECT_DOUBLE_EQ(two[0], xyz[2]);
  EXPECT_DOUBLE_EQ(two[1], xyz[0]);
  EXPECT_DOUBLE_EQ(one[0], xyz[1]);
  EXPECT_NE(error_of([&] { zx.extract(d, xyz, w); }).find("expected room for 2 values, found 3"), std::string::npos);

  const auto fails = [&](const std::string& extra) {
    return error_of([&] { EndEffectorPosition e(config(wrist + extra)); });
  };
  EXPECT_THAT(fails("axes = [\"x\", \"x\"]"), testing::HasSubstr("key 'axes': axis \"x\" is given twice"));
  EXPECT_THAT(fails("axes = []"), testing::HasSubstr("key 'axes': expected at least one"));
  EXPECT_THAT(fails("axes = [\"w\"]"), testing::HasSubstr("key 'axes[0]': expected one of x, y, z, found \"w\""));
  EXPECT_THAT(fails("axes = [\"x\", \"z\"]\nnames = [\"a\", \"b\", \"c\"]"),
              testing::HasSubstr("key 'names': expected 2 names (one per axis: x, z), found 3"));
}

TEST(WrenchAxis, PicksOneComponent) {
  sim::SimbodySimulator sim(kUrdf, kIron);
  std::vector<double> q = sim.joint_positions();
  q[2] = -15 * kDeg, q[3] = -23 * kDeg, q[5] = 26 * kDeg;
  sim.move(q);
  std::vector<double> state(sim.feature_names().size());  // ee_x ee_y ee_z fx fy fz tx ty tz
  sim.features(state);
  const WrenchAxis fz(config("axis = \"fz\""));
  EXPECT_EQ(fz.names(), std::vector<std::string>{"fz"});
  double v = 0;
  WorldEstimate w;
  fz.extract(sim.sense_sensors(), std::span<double>(&v, 1), w);
  EXPECT_EQ(v, state[5]);
  EXPECT_LT(v, 0.0);
  const WrenchAxis tx(config("axis = \"tx\""));
  EXPECT_EQ(tx.names(), std::vector<std::string>{"tx"});
  tx.extract(sim.sense_sensors(), std::span<double>(&v, 1), w);
  EXPECT_EQ(v, state[6]);  // the simulator's fast path gives every axis the sensor reads
  EXPECT_NE(error_of([] { WrenchAxis a(config("axis = \"fw\"")); }).find("fw"), std::string::npos);
  EXPECT_NE(error_of([&] { fz.extract(SensorData{}, std::span<double>(&v, 1), w); }).find("no wrench"),
            std::string::npos);
}

TEST(FeaturePlugins, LoadThroughThePluginLoader) {
  PluginLoader loader({CGDA_PLUGIN_DIR});
  auto area = loader.create<Feature>("painted_area", config(""));
  EXPECT_EQ(area->names(), std::vector<std::string>{"painted_percent"});
  auto ee = loader.create<Feature>("ee_position", config("model = \"teo/teo.urdf\"\nworld = \"worlds/iron.toml\""));
  EXPECT_EQ(ee->names().size(), 3u);
  auto fz = loader.create<Feature>("wrench_axis", config("axis = \"fz\""));
  EXPECT_EQ(fz->names(), std::vector<std::string>{"fz"});
  // Through the plugins as well: the image path agrees with the state path.
  sim::SimbodySimulator sim(kUrdf, kPaint);
  sim.intervene("paint_cells", Config::parse("cells = [1, 2, 3, 20, 40]", "test"));
  double percent = 0;
  WorldEstimate w;
  area->extract(sim.sense_sensors(), std::span<double>(&percent, 1), w);
  EXPECT_DOUBLE_EQ(percent, 5 * 100.0 / 64);
}

}  // namespace
}  // namespace cgda::features
