// Tests of the simbody simulator plugin: the TEO model against an
// independent forward kinematics of the reference URDF, the paint wall
// (reach, path painting), the iron contact, worlds made of other objects
// (none, a rigid box, a third-party object type), bad input, and the plugin.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <fmt/format.h>

#include "cgda/action_model.h"
#include "cgda/error.h"
#include "cgda/plugin.h"
#include "cgda/recognition.h"
#include "arm_pose.h"
#include "simbody_simulator.h"

namespace cgda::sim {
namespace {

using test::arm;
using test::kDeg;
const std::filesystem::path kConfigs = std::filesystem::path(CGDA_SOURCE_DIR) / "configs";
const std::filesystem::path kUrdf = kConfigs / "teo/teo.urdf";
const std::filesystem::path kPaint = kConfigs / "worlds/paint.toml";
const std::filesystem::path kIron = kConfigs / "worlds/iron.toml";
const std::filesystem::path kTemp = std::filesystem::temp_directory_path() / "cgda_simbody_test";

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `text` with `from` replaced by `to` into a temporary file.
std::filesystem::path variant(const std::filesystem::path& original, const std::string& name, const std::string& from,
                              const std::string& to) {
  std::string text = read(original);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  std::filesystem::create_directories(kTemp);
  const auto file = kTemp / name;
  std::ofstream(file) << text;
  return file;
}

// Writes a world file.
std::filesystem::path world_file(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kTemp);
  const auto file = kTemp / name;
  std::ofstream(file) << text;
  return file;
}

// Index of a feature by name (-1 if absent).
int feature(const Simulator& sim, const std::string& name) {
  const auto names = sim.feature_names();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::vector<double> features_of(const Simulator& sim) {
  std::vector<double> f(sim.feature_names().size());
  sim.features(f);
  return f;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no cgda::Error thrown)";
}

// Independent forward kinematics: a 4x4 product over the reference TEO URDF
// (../shared), parsed with urdfdom, from the root link to `link`.
Eigen::Matrix4d reference_fk(const urdf::ModelInterface& model, const std::string& link,
                             const std::map<std::string, double>& q) {
  std::vector<urdf::JointConstSharedPtr> chain;
  for (auto l = model.getLink(link); l->parent_joint; l = model.getLink(l->parent_joint->parent_link_name))
    chain.insert(chain.begin(), l->parent_joint);
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (const auto& j : chain) {
    const auto& o = j->parent_to_joint_origin_transform;
    Eigen::Matrix4d origin = Eigen::Matrix4d::Identity();
    origin.block<3, 3>(0, 0) =
        Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).toRotationMatrix();
    origin.block<3, 1>(0, 3) = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
    Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
    if (j->type == urdf::Joint::REVOLUTE) {
      const auto it = q.find(j->name);
      const double angle = it == q.end() ? 0.0 : it->second;
      motion.block<3, 3>(0, 0) =
          Eigen::AngleAxisd(angle, Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized()).toRotationMatrix();
    }
    t = t * origin * motion;
  }
  return t;
}

TEST(TeoModel, ToolPositionsAgreeWithIndependentKinematicsOfTheReferenceUrdf) {
  const auto reference = urdf::parseURDFFile(std::string(CGDA_SHARED_DIR) + "/models/teo/TEO.urdf");
  ASSERT_TRUE(reference);
  SimbodySimulator sim(kUrdf, kPaint, false);
  const Eigen::Vector3d tool = sim.world().robot.tool.offset.translation();
  const auto limits = sim.joint_limits();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> q(limits.size());
    std::map<std::string, double> named;
    for (std::size_t i = 0; i < q.size(); ++i) {
      q[i] = std::uniform_real_distribution<double>(limits[i].first, limits[i].second)(rng);
      named[sim.joint_names()[i]] = q[i];
    }
    sim.move(q);
    const Eigen::Matrix4d t = reference_fk(*reference, sim.world().robot.tool.link, named);
    const Eigen::Vector3d expected = t.block<3, 3>(0, 0) * tool + t.block<3, 1>(0, 3);
    EXPECT_LT((sim.tool_position() - expected).norm(), 1e-9) << "trial " << trial;
    // The Simbody system built from the same model puts the tool at the same place.
    EXPECT_LT((sim.simbody_tool_position() - expected).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(TeoModel, JointLimitsComeFromTheModelAndTargetsAreClamped) {
  SimbodySimulator sim(kUrdf, kPaint, false);
  const auto& names = sim.joint_names();
  ASSERT_EQ(names.size(), 8u);
  EXPECT_EQ(names[0], "waist_yaw");
  EXPECT_EQ(names[2], "r_shoulder_pitch");
  EXPECT_EQ(names[7], "r_wrist_pitch");
  const auto limits = sim.joint_limits();
  EXPECT_NEAR(limits[2].first, -0.785398163397, 1e-12);
  EXPECT_NEAR(limits[2].second, 1.2217304764, 1e-12);
  std::vector<double> q(8, 0.0);
  q[2] = 3.0;
  sim.move(q);
  EXPECT_DOUBLE_EQ(sim.joint_positions()[2], limits[2].second);
}

// --- paint ---------------------------------------------------------------------

TEST(SimbodyPaint, EveryCellIsReachableAndAnUnreachableWallIsAnError) {
  // Construction checks reach (throws otherwise).
  SimbodySimulator sim(kUrdf, kPaint);
  EXPECT_EQ(sim.object_state("wall").size(), 64u);
  const auto far = variant(kPaint, "far.toml", "\nxyz = [0.59, -0.35, 0.27]", "\nxyz = [1.5, -0.35, 0.27]");
  const std::string e = error_of([&] { SimbodySimulator s(kUrdf, far); });
  EXPECT_NE(e.find("64 of 64 cells the tool cannot reach"), std::string::npos) << e;
  const auto high = variant(kPaint, "high.toml", "\nxyz = [0.59, -0.35, 0.27]", "\nxyz = [0.59, -0.35, 0.45]");
  const std::string e2 = error_of([&] { SimbodySimulator s(kUrdf, high); });
  EXPECT_NE(e2.find("cells the tool cannot reach"), std::string::npos) << e2;
  EXPECT_NE(e2.find("row 0"), std::string::npos) << e2;
}

// The wall as the tests see it: its pose from the world, its grid from the
// world file's keys (the simulator itself knows neither).
struct TestWall {
  Eigen::Isometry3d pose;
  int rows = 8, cols = 8;
  double cell_width_m = 0.09, cell_height_m = 0.065, touch_m = 0.005, depth_m = 0.05;
  int cell_at(double y, double z) const {
    const double u = (cols * cell_width_m / 2 - y) / cell_width_m, v = (rows * cell_height_m / 2 - z) / cell_height_m;
    if (!(u >= 0 && u < cols && v >= 0 && v < rows)) return -1;
    return static_cast<int>(v) * cols + static_cast<int>(u);
  }
  Eigen::Vector3d cell_centre(int cell) const {  // wall frame
    return {0, cols * cell_width_m / 2 - (cell % cols + 0.5) * cell_width_m,
            rows * cell_height_m / 2 - (cell / cols + 0.5) * cell_height_m};
  }
};
TestWall wall_of(const SimbodySimulator& sim) {
  TestWall w;
  const Config world = Config::load(sim.world().file);
  for (std::size_t k = 0; k < sim.world().objects.size(); ++k) {
    if (sim.world().objects[k].name != "wall") continue;
    const Config t = world.get_tables("objects")[k];
    w.pose = sim.world().objects[k].pose;
    w.rows = static_cast<int>(t.get_int("rows"));
    w.cols = static_cast<int>(t.get_int("cols"));
    w.cell_width_m = t.get_number("cell_width_m");
    w.cell_height_m = t.get_number("cell_height_m");
    w.touch_m = t.get_number("touch_m");
    w.depth_m = t.get_number("depth_m");
  }
  return w;
}

// The straight joint path from -> to, densely sampled: the cells its tip
// touches and the tip's wall-plane points inside the paint box.
struct DensePath {
  std::set<int> cells;
  std::vector<Eigen::Vector2d> points;  // wall frame (y, z)
};
DensePath densely_sampled(const SimbodySimulator& sim, const std::vector<double>& from,
                          const std::vector<double>& to) {
  const TestWall wall = wall_of(sim);
  SimbodySimulator probe(sim);
  DensePath path;
  const int n = 20000;
  std::vector<double> q(from.size());
  for (int k = 0; k <= n; ++k) {
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = from[i] + (to[i] - from[i]) * k / n;
    probe.sync(SensorData{0, sim.joint_names(), q, {}, {}, {}});
    const Eigen::Vector3d p = wall.pose.inverse() * probe.tool_position();
    if (p.x() >= -wall.touch_m && p.x() <= wall.depth_m) {
      path.points.emplace_back(p.y(), p.z());
      const int c = wall.cell_at(p.y(), p.z());
      if (c >= 0) path.cells.insert(c);
    }
  }
  return path;
}

// How close the path comes to a cell (0 when it enters it) [m].
double distance_to_cell(const TestWall& wall, int cell, const DensePath& path) {
  const Eigen::Vector3d c = wall.cell_centre(cell);
  double best = 1e9;
  for (const auto& p : path.points) {
    const double dy = std::max(0.0, std::abs(p.x() - c.y()) - wall.cell_width_m / 2);
    const double dz = std::max(0.0, std::abs(p.y() - c.z()) - wall.cell_height_m / 2);
    best = std::min(best, std::hypot(dy, dz));
  }
  return best;
}

std::set<int> painted(const SimbodySimulator& sim) {
  std::set<int> out;
  const auto cells = sim.object_state("wall");
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (cells[c] > 0.5) out.insert(static_cast<int>(c));
  return out;
}

// The painted cells are the cells the path crosses; the only cells allowed to
// differ are those the true (curved) path merely grazes at a corner, within
// `tolerance` of it, where the chord between sub-steps may pass either side.
void expect_paints_path(const SimbodySimulator& sim, const DensePath& path, double tolerance) {
  const std::set<int> got = painted(sim);
  std::set<int> diff;
  std::set_symmetric_difference(got.begin(), got.end(), path.cells.begin(), path.cells.end(),
                                std::inserter(diff, diff.begin()));
  for (int c : diff) {
    EXPECT_LT(distance_to_cell(wall_of(sim), c, path), tolerance)
        << "cell " << c << (got.count(c) ? " painted but off the path" : " on the path but not painted");
  }
  EXPECT_LE(diff.size(), 2u);
}

TEST(SimbodyPaint, SweepsAcrossTheWallPaintEveryCellOnThePath) {
  SimbodySimulator sim(kUrdf, kPaint);
  // From a pose with the brush on the wall, sweep the shoulder roll across it,
  // then the elbow, then all three: painted cells are those the path crosses.
  struct Sweep {
    double a[3], b[3];
  };
  const Sweep sweeps[] = {{{-30, -5, 60}, {-30, -65, 60}},
                          {{-40, -20, 20}, {-40, -20, 95}},
                          {{-10, -60, 40}, {-44, -10, 90}}};
  std::size_t total = 0;
  for (const auto& s : sweeps) {
    const auto from = arm(sim, s.a[0], s.a[1], s.a[2]);
    const auto to = arm(sim, s.b[0], s.b[1], s.b[2]);
    sim.reset();
    sim.sync(SensorData{0, sim.joint_names(), from, {}, {}, {}});
    sim.move(to);
    const DensePath path = densely_sampled(sim, from, to);
    expect_paints_path(sim, path, 0.001);
    total += path.cells.size();
    EXPECT_DOUBLE_EQ(features_of(sim)[static_cast<std::size_t>(feature(sim, "painted_percent"))],
                     100.0 * static_cast<double>(painted(sim).size()) / 64);
  }
  EXPECT_GT(total, 12u);  // the sweeps really cross the wall
}

TEST(SimbodyPaint, CoarseSubStepsSkipNoCell) {
  // With 15-degree sub-steps (tip samples some 20 cm apart, three cells) the
  // grid traversal still marks every cell between samples: only cells near
  // the path, where the 15-degree chord leaves the arc, may differ.
  const auto coarse = variant(kPaint, "coarse.toml", "max_step_deg = 2.0", "max_step_deg = 15.0");
  SimbodySimulator rough(kUrdf, coarse);
  const auto from = arm(rough, -30, -5, 60), to = arm(rough, -30, -65, 60);
  rough.sync(SensorData{0, rough.joint_names(), from, {}, {}, {}});
  rough.move(to);
  const DensePath path = densely_sampled(rough, from, to);
  EXPECT_GE(path.cells.size(), 5u);
  expect_paints_path(rough, path, 0.03);
}

TEST(SimbodyPaint, ResetCloneSyncAndDeterminism) {
  SimbodySimulator sim(kUrdf, kPaint);
  const auto to = arm(sim, -30, -40, 70);
  sim.move(to);
  const auto cells = painted(sim);
  auto copy = sim.clone();
  sim.reset();
  EXPECT_EQ(painted(sim).size(), 0u);
  EXPECT_EQ(sim.joint_positions(), SimbodySimulator(kUrdf, kPaint).joint_positions());
  auto* c = dynamic_cast<SimbodySimulator*>(copy.get());
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(painted(*c), cells);
  sim.move(to);
  EXPECT_EQ(painted(sim), cells);  // deterministic
  // Sync takes painted cells from a world estimate and joints by name.
  SensorData seen;
  seen.joint_names = {"r_elbow_pitch", "not_in_model"};
  seen.joint_positions = {0.5, 1.0};
  seen.world["painted_cells"] = std::vector<double>(64, 0.0);
  seen.world["painted_cells"][9] = 1;
  sim.sync(seen);
  EXPECT_EQ(painted(sim), std::set<int>{9});
  EXPECT_DOUBLE_EQ(sim.joint_positions()[5], 0.5);
  seen.world["painted_cells"].resize(10);
  EXPECT_NE(error_of([&] { sim.sync(seen); }).find("expected 64"), std::string::npos);
}

// copy_state_from: what a strategy does before each candidate instead of a
// clone. The copy must behave as a clone would, bit for bit, for paint and
// iron (contact force included), and refuse a simulator of another world.
TEST(SimbodyCopyState, BehavesAsACloneAndRefusesAnotherWorld) {
  for (const auto& world : {kPaint, kIron}) {
    SimbodySimulator origin(kUrdf, world);
    origin.move(arm(origin, -15, -23, 26));
    origin.intervene("push_joint", Config::parse("joint = \"r_elbow_pitch\"\ndelta_deg = 5", "test"));
    const auto clone = origin.clone();
    auto reused = origin.clone();
    reused->move(arm(origin, 10, -60, 90));  // somewhere else entirely
    ASSERT_TRUE(reused->copy_state_from(origin));
    const int n = static_cast<int>(origin.feature_names().size());
    std::vector<double> a(static_cast<std::size_t>(n)), b(static_cast<std::size_t>(n));
    clone->features(a);
    reused->features(b);
    EXPECT_EQ(a, b) << world;
    EXPECT_EQ(clone->joint_positions(), reused->joint_positions()) << world;
    // The same next move from both: the same world afterwards.
    clone->move(arm(origin, -20, -30, 40));
    reused->move(arm(origin, -20, -30, 40));
    clone->features(a);
    reused->features(b);
    EXPECT_EQ(a, b) << world;
    if (world == kPaint) {
      EXPECT_EQ(painted(*dynamic_cast<SimbodySimulator*>(clone.get())),
                painted(*dynamic_cast<SimbodySimulator*>(reused.get())));
    }
  }
  SimbodySimulator paint(kUrdf, kPaint), iron(kUrdf, kIron);
  EXPECT_FALSE(paint.copy_state_from(iron));
}

// The mind and the simulated robot load the same files: one world is built
// (and reach-checked) for both, and each has a state of its own. Files that
// read otherwise, even under the same name, make another world.
TEST(SimbodyCopyState, SimulatorsOfTheSameFilesShareOneWorldAndNothingElse) {
  SimbodySimulator mind(kUrdf, kPaint), robot(kUrdf, kPaint);
  EXPECT_EQ(&mind.world(), &robot.world()) << "the same files: one world";
  robot.sync(SensorData{0, robot.joint_names(), arm(robot, -30, -5, 60), {}, {}, {}});
  robot.move(arm(robot, -30, -65, 60));  // a sweep across the wall
  ASSERT_FALSE(painted(robot).empty());
  EXPECT_TRUE(painted(mind).empty()) << "each has its own state";
  ASSERT_TRUE(mind.copy_state_from(robot));
  EXPECT_EQ(painted(mind), painted(robot));
  EXPECT_EQ(mind.joint_positions(), robot.joint_positions());
  SimbodySimulator unchecked(kUrdf, kPaint, /*check_reach=*/false);
  EXPECT_NE(&unchecked.world(), &mind.world()) << "a world not reach-checked is not the checked one";
  const auto file = variant(kPaint, "rewritten.toml", "noise_sigma = 12.0", "noise_sigma = 12.0");
  SimbodySimulator before(kUrdf, file);
  variant(kPaint, "rewritten.toml", "noise_sigma = 12.0", "noise_sigma = 0.0");
  SimbodySimulator after(kUrdf, file);
  EXPECT_NE(&after.world(), &before.world()) << "the file changed: another world";
  EXPECT_FALSE(after.copy_state_from(before));
}

TEST(SimbodyPaint, InterventionsPaintCellsAndPushJoints) {
  SimbodySimulator sim(kUrdf, kPaint);
  sim.intervene("paint_cells", Config::parse("cells = [0, 63, 7]", "test"));
  EXPECT_EQ(painted(sim), (std::set<int>{0, 7, 63}));
  sim.intervene("clean_cells", Config::parse("cells = [7]", "test"));
  EXPECT_EQ(painted(sim), (std::set<int>{0, 63}));
  const double before = sim.joint_positions()[5];
  sim.intervene("push_joint", Config::parse("joint = \"r_elbow_pitch\"\ndelta_deg = 10", "test"));
  EXPECT_NEAR(sim.joint_positions()[5], before + 10 * kDeg, 1e-12);
  EXPECT_NE(error_of([&] { sim.intervene("paint_cells", Config::parse("cells = [64]", "test")); }).find("0..63"),
            std::string::npos);
  EXPECT_NE(error_of([&] { sim.intervene("wave", Config::parse("", "test")); }).find("unknown intervention 'wave'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { sim.intervene("move_board", Config::parse("dz = 0.01", "test")); }).find("board"),
            std::string::npos);
  EXPECT_NE(error_of([&] { sim.intervene("paint_cells", Config::parse("cells = [1]\ncolour = 2", "test")); })
                .find("colour"),
            std::string::npos);
}

TEST(SimbodyPaint, SenseRendersTheCameraImage) {
  SimbodySimulator sim(kUrdf, kPaint);
  const SensorData d = sim.sense_sensors();
  ASSERT_TRUE(d.image.has_value());
  EXPECT_EQ(d.image->width, 320);
  EXPECT_EQ(d.image->height, 240);
  EXPECT_EQ(d.image->rgb.size(), 320u * 240u * 3u);
  EXPECT_FALSE(d.wrench.has_value());
  EXPECT_EQ(d.joint_positions, sim.joint_positions());
}

// The camera's noise is each instance's own, part of its state: a clone,
// a copied state and a reset see the frames the original would see from
// that state, whatever other instances rendered meanwhile (so that
// candidates evaluated on clones in other threads give the same frames).
TEST(SimbodyCamera, EachInstanceHasItsOwnNoiseCarriedByCloneCopyAndReset) {
  SimbodySimulator sim(kUrdf, kPaint);  // noise_sigma = 12
  const auto frame = [](const Simulator& s) { return s.sense_sensors().image->rgb; };
  const std::unique_ptr<Simulator> early = sim.clone();
  const auto first = frame(sim), second = frame(sim);
  ASSERT_NE(first, second) << "a noisy camera draws fresh noise per frame";
  EXPECT_EQ(frame(*early), first) << "the clone's generator did not move with the original's frames";
  EXPECT_EQ(frame(*early), second);
  const std::unique_ptr<Simulator> copy = sim.clone();
  ASSERT_TRUE(copy->copy_state_from(*early));  // early has drawn two frames: the third is next
  const auto third = frame(sim);
  EXPECT_EQ(frame(*copy), third);
  EXPECT_EQ(frame(*early), third);
  sim.reset();
  EXPECT_EQ(frame(sim), first) << "reset starts the noise over";
  // Two clones rendering in two threads at once give the frames each would alone.
  std::vector<std::uint8_t> a, b;
  const std::unique_ptr<Simulator> left = early->clone(), right = early->clone();
  std::thread ta([&] { for (int k = 0; k < 20; ++k) a = frame(*left); });
  std::thread tb([&] { for (int k = 0; k < 20; ++k) b = frame(*right); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, b);
}

// --- iron ----------------------------------------------------------------------

TEST(SimbodyIron, PressingDeeperGivesMoreForce) {
  SimbodySimulator sim(kUrdf, kIron);
  EXPECT_EQ(sim.feature_names(), (std::vector<std::string>{"ee_x", "ee_y", "ee_z", "fx", "fy", "fz", "tx", "ty", "tz"}));
  // Pressing posture near the demonstrated one; raise the board millimetre
  // by millimetre into the iron.
  sim.move(arm(sim, -15, -23, 26));
  std::vector<double> f(9);  // ee_x ee_y ee_z fx fy fz tx ty tz
  sim.features(f);
  double previous = f[5];
  EXPECT_LT(previous, 0.0);  // already touching: presses (negative Fz, as the JR3 read)
  for (int mm = 1; mm <= 10; ++mm) {
    sim.intervene("move_board", Config::parse("dz = 0.001", "test"));
    sim.features(f);
    EXPECT_LT(f[5], previous - 1.0) << mm << " mm higher";
    previous = f[5];
  }
  // Lifted off the board: no contact force, the sensor reads its offset (the
  // hand and the iron it carries, as the JR3 read out of contact).
  sim.move(arm(sim, -15, -23, 60));
  sim.features(f);
  EXPECT_EQ(f[5], sim.world().sensor->force_offset.z());
}

TEST(SimbodyIron, ForceGrowsWithPenetrationLikeHertzContact) {
  SimbodySimulator sim(kUrdf, kIron);
  const auto q = arm(sim, -15, -23, 26);
  sim.move(q);
  const double offset = sim.world().sensor->force_offset.z();
  // Find the board height where contact begins, then read 2 and 8 mm deeper.
  double lo = -0.2, hi = 0.2;
  for (int k = 0; k < 60; ++k) {
    const double mid = (lo + hi) / 2;
    SimbodySimulator s(sim);
    s.sync(SensorData{0, {}, {}, {}, {}, {{"board_offset_m", {mid}}}});
    (s.wrench()[2] < offset ? hi : lo) = mid;
  }
  auto force_at = [&](double depth) {
    SimbodySimulator s(sim);
    s.sync(SensorData{0, {}, {}, {}, {}, {{"board_offset_m", {lo + depth}}}});
    return offset - s.wrench()[2];  // the contact force alone
  };
  const double f2 = force_at(0.002), f8 = force_at(0.008);
  // Hertz: F ~ depth^1.5, so 4 times deeper is 8 times the force.
  EXPECT_NEAR(f8 / f2, 8.0, 0.05 * 8.0);
  // About the demonstrated 30 N within a few millimetres (5 mm here).
  const double f5 = force_at(0.005);
  EXPECT_GT(f5, 20.0);
  EXPECT_LT(f5, 45.0);
  std::printf("iron contact: F(2 mm) = %.1f N, F(5 mm) = %.1f N, F(8 mm) = %.1f N\n", f2, f5, f8);
}

double last_solution[3];

// Best right-arm angles (inside the reach ranges) for a goal: grid, then
// pattern search. Returns the joint vector.
std::vector<double> solve(const SimbodySimulator& sim, const std::function<double(SimbodySimulator&)>& cost,
                          const double* start = nullptr) {
  SimbodySimulator s(sim);
  const double lo[3] = {-45, -70, -10}, hi[3] = {15, 15, 100};
  double best = 1e300, x[3] = {0, 0, 0};
  auto eval = [&](const double* g) {
    s.reset();
    s.move(arm(sim, g[0], g[1], g[2]));
    return cost(s);
  };
  if (start) {
    std::copy(start, start + 3, x);
    best = eval(x);
  }
  for (double a = lo[0]; a <= hi[0] && !start; a += 4)
    for (double b = lo[1]; b <= hi[1]; b += 4)
      for (double c = lo[2]; c <= hi[2]; c += 4) {
        const double g[3] = {a, b, c};
        const double v = eval(g);
        if (v < best) best = v, x[0] = a, x[1] = b, x[2] = c;
      }
  for (double step = 2; step > 0.01; step /= 2) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int k = 0; k < 3; ++k)
        for (double sgn : {-1.0, 1.0}) {
          double g[3] = {x[0], x[1], x[2]};
          g[k] = std::clamp(g[k] + sgn * step, lo[k], hi[k]);
          const double v = eval(g);
          if (v < best) best = v, x[0] = g[0], x[1] = g[1], x[2] = g[2], improved = true;
        }
    }
  }
  last_solution[0] = x[0], last_solution[1] = x[1], last_solution[2] = x[2];
  return arm(sim, x[0], x[1], x[2]);
}

TEST(SimbodyIron, GeneralizedIronGoalsAreReachable) {
  const ActionModel model = read_action_model(kConfigs / "models/iron.txt");
  ASSERT_EQ(model.m(), 4);
  SimbodySimulator sim(kUrdf, kIron);
  std::vector<double> f(9);  // ee_x ee_y ee_z fx fy fz tx ty tz
  for (int j = 0; j < model.n(); ++j) {
    const Eigen::Vector3d goal = model.goals.block<1, 3>(j, 0).transpose();
    const auto q = solve(sim, [&](SimbodySimulator& s) { return (s.tool_position() - goal).norm(); });
    sim.reset();
    sim.move(q);
    EXPECT_LT((sim.tool_position() - goal).norm(), 0.003) << "goal " << j;
  }
  // The demonstrated press: about -30 N with the TCP at goal 5's position
  // give or take a few millimetres (from the position solution, press).
  const Eigen::Vector4d press = model.goals.row(5).transpose();
  solve(sim, [&](SimbodySimulator& s) { return (s.tool_position() - press.head<3>()).norm(); });
  const double start[3] = {last_solution[0], last_solution[1], last_solution[2]};
  const auto q = solve(
      sim,
      [&](SimbodySimulator& s) {
        s.features(f);
        return std::hypot((s.tool_position() - press.head<3>()).norm() / 0.003, (f[5] - press[3]) / 1.0);
      },
      start);
  sim.reset();
  sim.move(q);
  sim.features(f);
  EXPECT_LT((sim.tool_position() - press.head<3>()).norm(), 0.005);
  EXPECT_NEAR(f[5], press[3], 2.0);
  std::printf("iron press: |ee - goal 5| = %.1f mm, fz = %.1f N (goal %.1f N)\n",
              1000 * (sim.tool_position() - press.head<3>()).norm(), f[5], press[3]);
}

TEST(SimbodyIron, StartsWhereTheDemonstrationsStartedAndReadsTheirSensorOffset) {
  // The world's initial posture is the demonstrated start X_0: the iron held
  // above the board, the JR3 reading what it carries (not tared), so that
  // OET's first perception localizes at goal 0 (eq. 5).
  const ActionModel model = read_action_model(kConfigs / "models/iron.txt");
  SimbodySimulator sim(kUrdf, kIron);
  std::vector<double> f(9);  // ee_x ee_y ee_z fx fy fz tx ty tz
  sim.features(f);
  const Eigen::Vector4d start(f[0], f[1], f[2], f[5]);
  EXPECT_LT((start.head<3>() - model.goals.block<1, 3>(0, 0).transpose()).norm(), 0.001);
  EXPECT_NEAR(f[5], model.goals(0, 3), 0.1);
  EXPECT_EQ(sim.simbody_tool_position().z() > sim.world().objects[0].pose.translation().z(), true);
  const Eigen::VectorXd scales = Eigen::Vector4d(1, 1, 1, 300);
  EXPECT_EQ(localize(Eigen::VectorXd(start), model.goals, scales, 0, std::nullopt), 0);
  // Out of contact the reading is the offset whatever the posture; without
  // the key the sensor is tared.
  sim.move(arm(sim, -20, -29, 32));
  sim.features(f);
  EXPECT_EQ(f[5], 5.8);
  EXPECT_EQ(sim.sense_sensors().wrench.value()[0], 0.0);
  const auto tared = variant(kIron, "tared.toml", "force_offset_n = [0.0, 0.0, 5.8]", "");
  SimbodySimulator bare(kUrdf, tared);
  bare.features(f);
  EXPECT_EQ(f[5], 0.0);
  const auto bad = variant(kIron, "offset.toml", "force_offset_n = [0.0, 0.0, 5.8]", "force_offset_n = [5.8]");
  const std::string e = error_of([&] { SimbodySimulator s(kUrdf, bad); });
  EXPECT_NE(e.find("key 'sensor.force_offset_n': expected 3 numbers, found 1"), std::string::npos) << e;
}

TEST(SimbodyIron, SenseReportsTheWrench) {
  SimbodySimulator sim(kUrdf, kIron);
  sim.move(arm(sim, -15, -23, 26));
  const SensorData d = sim.sense_sensors();
  ASSERT_TRUE(d.wrench.has_value());
  EXPECT_FALSE(d.image.has_value());
  std::vector<double> f(9);  // ee_x ee_y ee_z fx fy fz tx ty tz
  sim.features(f);
  EXPECT_EQ((*d.wrench)[2], f[5]);
  EXPECT_NE(error_of([&] { sim.intervene("move_board", Config::parse("dx = 0.1", "test")); }).find("only 'dz'"),
            std::string::npos);
}

// --- worlds of other objects ---------------------------------------------------

const std::string kTeoTool = "[tool]\nlink = \"r_wrist_pitch_link\"\nxyz = [0.0, 0.0, -0.12]\n";
const std::string kIronRobot =
    "[robot]\ninitial_deg = { r_shoulder_pitch = -5.1, r_shoulder_roll = -31.2, r_shoulder_yaw = 30.0, "
    "r_elbow_pitch = 55.0, r_wrist_yaw = 45.0 }\n";
const std::string kWristSensor = "[sensor]\nlink = \"r_wrist_pitch_link\"\nxyz = [0.0, 0.0, -0.056]\n";

TEST(SimbodyObjects, AWorldWithNoObjectsOnlyMovesTheArm) {
  const auto empty = world_file("empty.toml", kTeoTool);
  SimbodySimulator sim(kUrdf, empty);
  EXPECT_EQ(sim.feature_names(), (std::vector<std::string>{"ee_x", "ee_y", "ee_z"}));
  const SensorRequest p = sim.provides();
  EXPECT_FALSE(p.wrench);
  EXPECT_FALSE(p.image);
  EXPECT_FALSE(p.world);
  const auto q = arm(sim, -20, -30, 40);
  sim.move(q);
  const auto f = features_of(sim);
  EXPECT_EQ(Eigen::Vector3d(f[0], f[1], f[2]), sim.tool_position());
  EXPECT_LT((sim.simbody_tool_position() - sim.tool_position()).norm(), 1e-9);
  EXPECT_EQ(sim.joint_positions(), q);
  SensorData d;
  sim.sense(SensorRequest::all(), d);
  EXPECT_FALSE(d.wrench.has_value());
  EXPECT_FALSE(d.image.has_value());
  EXPECT_TRUE(d.world.empty());
  EXPECT_EQ(d.joint_positions, q);
  // push_joint is the simulator's own; nothing else is known here.
  sim.intervene("push_joint", Config::parse("joint = \"r_elbow_pitch\"\ndelta_deg = 5", "test"));
  EXPECT_NEAR(sim.joint_positions()[5], q[5] + 5 * kDeg, 1e-12);
  const std::string e = error_of([&] { sim.intervene("paint_cells", Config::parse("cells = [1]", "test")); });
  EXPECT_NE(e.find("unknown intervention 'paint_cells'"), std::string::npos) << e;
  EXPECT_NE(e.find("known: push_joint)"), std::string::npos) << e;
  EXPECT_NE(e.find("empty.toml"), std::string::npos) << e;
}

// A box the iron's sole presses on (a table instead of the board): the
// wrist sensor reads the contact like the board's, pressing down reads
// lower, and more so deeper; out of contact it reads nothing.
TEST(SimbodyObjects, TheToolPressingOnARigidBoxReadsAForce) {
  auto world_with_box_top_at = [&](double top_z) {
    return world_file("box.toml", kIronRobot + kTeoTool + kWristSensor +
                                      fmt::format("[[objects]]\ntype = \"rigid_box\"\nname = \"table\"\n"
                                                  "xyz = [0.3, -0.5, {}]\nsize_m = [0.4, 0.4, 0.1]\n"
                                                  "[[objects]]\ntype = \"contact_sphere\"\nlink = \"r_wrist_pitch_link\"\n"
                                                  "xyz = [-0.043, 0.0, -0.175]\nradius_m = 0.03\n",
                                                  top_z - 0.05));
  };
  std::vector<double> fz;
  for (double top : {-0.30, -0.140, -0.137, -0.134}) {
    SimbodySimulator sim(kUrdf, world_with_box_top_at(top));
    EXPECT_EQ(sim.feature_names(), (std::vector<std::string>{"ee_x", "ee_y", "ee_z", "fx", "fy", "fz", "tx", "ty", "tz"}));
    EXPECT_TRUE(sim.provides().wrench);
    sim.move(arm(sim, -15, -23, 26));  // the iron's pressing posture, over the box
    fz.push_back(features_of(sim)[5]);
    EXPECT_EQ(sim.sense_sensors().wrench.value()[2], fz.back());
  }
  std::printf("rigid box: fz = %.2f, %.2f, %.2f, %.2f N (box top far below, then 0, 3, 6 mm higher)\n", fz[0], fz[1],
              fz[2], fz[3]);
  EXPECT_EQ(fz[0], 0.0);  // far below the sole: no contact, a tared sensor
  EXPECT_LT(fz[1], -1.0);  // the box pushes the sole up: the hand pushes down
  EXPECT_LT(fz[2], fz[1] - 1.0);
  EXPECT_LT(fz[3], fz[2] - 1.0);
  EXPECT_GT(fz[3], -1000.0);
}

TEST(SimbodyObjects, TheCameraDrawsARigidBoxInView) {
  const auto boxed = world_file("box-camera.toml",
                                kTeoTool +
                                    "[camera]\nwidth = 64\nheight = 48\nfov_deg = 60\nposition_xyz = [0.0, 0.0, 0.5]\n"
                                    "look_at_xyz = [1.0, 0.0, 0.5]\n"
                                    "[[objects]]\ntype = \"rigid_box\"\nxyz = [1.0, 0.0, 0.5]\nsize_m = [0.2, 0.2, 0.2]\n"
                                    "colour = [10, 200, 30]\n");
  SimbodySimulator sim(kUrdf, boxed);
  EXPECT_TRUE(sim.provides().image);
  EXPECT_FALSE(sim.provides().wrench);
  const Image img = sim.sense_sensors().image.value();
  auto pixel = [&](int col, int row) {
    const auto* p = &img.rgb[(static_cast<std::size_t>(row) * img.width + col) * 3];
    return std::vector<int>{p[0], p[1], p[2]};
  };
  EXPECT_EQ(pixel(32, 24), (std::vector<int>{10, 200, 30}));  // the box, straight ahead
  EXPECT_EQ(pixel(0, 0), (std::vector<int>{45, 45, 50}));     // background at the corner
}

// A box between the camera and the wall: the detector would read it as
// painted cells, so the frame is refused, naming both objects and the
// pixels covered. Without noise, those are exactly the box's pixels in the
// frame, since the box stands wholly in front of the wall.
TEST(SimbodyCamera, ABoxBeforeTheWallIsAnErrorNamingIt) {
  const std::string box =
      "\n[[objects]]\ntype = \"rigid_box\"\nname = \"crate\"\nxyz = [0.32, -0.175, 0.45]\n"
      "size_m = [0.08, 0.08, 0.08]\ncolour = [200, 120, 20]\n";
  const auto quiet = variant(kPaint, "paint-quiet.toml", "noise_sigma = 12.0", "noise_sigma = 0.0");
  const auto boxed = variant(quiet, "paint-boxed.toml", "seed = 1", "seed = 1\n" + box);
  SimbodySimulator sim(kUrdf, boxed);
  const std::string error = error_of([&] { (void)sim.sense_sensors(); });
  EXPECT_NE(error.find("object 'wall'"), std::string::npos) << error;
  EXPECT_NE(error.find("behind object 'crate'"), std::string::npos) << error;
  EXPECT_NE(error.find("paint-boxed.toml:"), std::string::npos) << error;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(error, m, std::regex(R"(\((\d+) of its (\d+) pixels\))"))) << error;
  const long hidden = std::stol(m[1]), wall = std::stol(m[2]);

  // The wall's pixels: every pixel not background in the same world with no
  // box.
  SimbodySimulator plain(kUrdf, quiet);
  const Image clean = plain.sense_sensors().image.value();
  const std::uint8_t background[3] = {45, 45, 50};
  long wall_pixels = 0;
  for (std::size_t p = 0; p < clean.rgb.size(); p += 3)
    wall_pixels += !std::equal(background, background + 3, &clean.rgb[p]);
  EXPECT_EQ(wall, wall_pixels);
  // The box alone before the same camera: every one of its pixels hides
  // the wall.
  const auto box_only = world_file("box-only.toml", kTeoTool +
                                                        "[camera]\nwidth = 320\nheight = 240\nfov_deg = 75.0\n"
                                                        "position_xyz = [0.05, 0.0, 0.63]\n"
                                                        "look_at_xyz = [0.59, -0.35, 0.27]\n" +
                                                        box);
  const Image alone = SimbodySimulator(kUrdf, box_only).sense_sensors().image.value();
  long crate = 0;
  for (std::size_t p = 0; p < alone.rgb.size(); p += 3) crate += alone.rgb[p] == 200 && alone.rgb[p + 1] == 120;
  EXPECT_EQ(hidden, crate);
  EXPECT_GT(hidden, 100);
  EXPECT_LT(hidden, wall);
}

// Out of view, whole or in part, is refused as well; a box that stands in
// view but not before the wall is not.
TEST(SimbodyCamera, AWallOutOfViewIsAnErrorAndABoxBesideItIsNot) {
  const auto away = variant(kPaint, "paint-away.toml", "look_at_xyz = [0.59, -0.35, 0.27]", "look_at_xyz = [0.59, 1.5, 0.27]");
  EXPECT_NE(error_of([&] { (void)SimbodySimulator(kUrdf, away).sense_sensors(); }).find("it is out of view"),
            std::string::npos);
  const auto narrow = variant(kPaint, "paint-narrow.toml", "fov_deg = 75.0", "fov_deg = 40.0");
  const std::string cut = error_of([&] { (void)SimbodySimulator(kUrdf, narrow).sense_sensors(); });
  EXPECT_NE(cut.find("partly out of view"), std::string::npos) << cut;
  const std::string beside =
      "seed = 1\n\n[[objects]]\ntype = \"rigid_box\"\nname = \"crate\"\nxyz = [0.59, 0.1, 0.2]\n"
      "size_m = [0.08, 0.08, 0.08]\ncolour = [200, 120, 20]\n";
  const auto quiet = variant(kPaint, "paint-quiet.toml", "noise_sigma = 12.0", "noise_sigma = 0.0");
  SimbodySimulator sim(kUrdf, variant(quiet, "paint-box-beside.toml", "seed = 1", beside));
  const Image img = sim.sense_sensors().image.value();
  long crate = 0;
  for (std::size_t p = 0; p < img.rgb.size(); p += 3) crate += img.rgb[p] == 200 && img.rgb[p + 1] == 120;
  EXPECT_GT(crate, 100);  // in the frame, and the frame is served
}

// An object type only the test plugin folder holds, named in a world file:
// the simulator loads it, lets it follow the tool, and serves its feature,
// estimate and intervention, with no change to the simulator.
TEST(SimbodyObjects, AThirdPartyObjectTypeIsLoadedByItsType) {
  SimbodySimulator probe(kUrdf, world_file("probe.toml", kTeoTool));
  const Eigen::Vector3d start = probe.tool_position();
  const auto counted = world_file(
      "counter.toml", fmt::format("[plugins]\npaths = [\"{}\"]\n{}[[objects]]\ntype = \"touch_counter\"\nname = "
                                  "\"counter\"\nxyz = [{}, {}, {}]\nradius_m = 0.02\n",
                                  CGDA_TEST_PLUGIN_DIR, kTeoTool, start.x(), start.y(), start.z()));
  SimbodySimulator sim(kUrdf, counted);
  EXPECT_EQ(sim.feature_names(), (std::vector<std::string>{"ee_x", "ee_y", "ee_z", "touches"}));
  EXPECT_TRUE(sim.provides().world);
  const auto here = sim.joint_positions();
  sim.move(here);  // no motion: one sub-step, at the counter
  EXPECT_EQ(features_of(sim)[3], 1.0);
  const auto away = arm(sim, -40, -60, 90);
  sim.move(away);  // leaves: only sub-steps that end near the start count
  const double left = features_of(sim)[3];
  EXPECT_LE(left, 3.0);
  sim.move(away);  // stays away: nothing more
  EXPECT_EQ(features_of(sim)[3], left);
  sim.move(here);  // comes back: at least the last sub-step ends at it
  const double back = features_of(sim)[3];
  EXPECT_GT(back, left);
  // Its state is the simulator's: clones and copies carry it, reset clears it.
  auto copy = sim.clone();
  EXPECT_EQ(features_of(*copy)[3], back);
  sim.reset();
  EXPECT_EQ(features_of(sim)[3], 0.0);
  ASSERT_TRUE(sim.copy_state_from(*copy));
  EXPECT_EQ(features_of(sim)[3], back);
  SensorData d;
  sim.sense(SensorRequest::all(), d);
  EXPECT_EQ(d.world.at("touches"), std::vector<double>{back});
  d.world["touches"] = {7.0};
  sim.sync(d);
  EXPECT_EQ(features_of(sim)[3], 7.0);
  sim.intervene("reset_touches", Config::parse("to = 1", "test"));
  EXPECT_EQ(features_of(sim)[3], 1.0);
  const std::string e = error_of([&] { sim.intervene("move_board", Config::parse("dz = 0.1", "test")); });
  EXPECT_NE(e.find("unknown intervention 'move_board'"), std::string::npos) << e;
  EXPECT_NE(e.find("reset_touches (object 'counter')"), std::string::npos) << e;
}

TEST(SimbodyObjects, AnUnknownTypeIsAnErrorNamingTheFileLineKeyAndTheTypesFound) {
  const auto typo = variant(kPaint, "typo.toml", "type = \"paintable_surface\"", "type = \"paintable_surfac\"");
  const std::string e = error_of([&] { SimbodySimulator s(kUrdf, typo); });
  EXPECT_NE(e.find("typo.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'objects[0].type'"), std::string::npos) << e;
  EXPECT_NE(e.find("no object plugin named 'paintable_surfac' (did you mean 'paintable_surface'?)"), std::string::npos)
      << e;
  for (const char* type : {"paintable_surface", "compliant_surface", "rigid_box", "contact_sphere"})
    EXPECT_NE(e.find(type), std::string::npos) << type << " not listed: " << e;
  // The line: the file's 'type' line of the first [[objects]] table.
  const std::string text = read(typo);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(text.find("type = \"paintable_surfac\"")), '\n'));
  EXPECT_NE(e.find(fmt::format("typo.toml:{}:", line)), std::string::npos) << e;
}

TEST(SimbodyObjects, PartsThatCannotBeAreErrors) {
  // Two objects giving one feature; an object that follows the tool fixed to
  // a link; a name used twice.
  const std::string wall = "[[objects]]\ntype = \"paintable_surface\"\nxyz = [0.59, -0.35, 0.27]\n";
  std::string e = error_of([&] { SimbodySimulator s(kUrdf, world_file("two.toml", kTeoTool + wall + wall)); });
  EXPECT_NE(e.find("gives feature 'painted_percent', which object 'paintable_surface1' gives already"),
            std::string::npos)
      << e;
  e = error_of([&] {
    SimbodySimulator s(kUrdf, world_file("held.toml", kTeoTool + "[[objects]]\ntype = \"paintable_surface\"\nlink = "
                                                                 "\"r_wrist_pitch_link\"\n"));
  });
  EXPECT_NE(e.find("cannot be fixed to a link"), std::string::npos) << e;
  e = error_of([&] {
    SimbodySimulator s(kUrdf, world_file("names.toml", kTeoTool + "[[objects]]\ntype = \"rigid_box\"\nname = \"a\"\n"
                                                                  "size_m = [1, 1, 1]\n[[objects]]\ntype = "
                                                                  "\"contact_sphere\"\nname = \"a\"\n"));
  });
  EXPECT_NE(e.find("found 'a' twice"), std::string::npos) << e;
}

// --- bad input -----------------------------------------------------------------

TEST(SimbodyBadInput, EachIsAClearError) {
  const auto dir = std::filesystem::temp_directory_path() / "cgda_simbody_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "broken.urdf") << "<robot name='x'><link name='a'/><joint name='j' type='revolute'>";
  std::string e = error_of([&] { SimbodySimulator s(dir / "broken.urdf", kPaint); });
  EXPECT_NE(e.find("broken.urdf: not a valid URDF"), std::string::npos) << e;

  e = error_of([&] { SimbodySimulator s(dir / "missing.urdf", kPaint); });
  EXPECT_NE(e.find("cannot read"), std::string::npos) << e;

  const auto joint = variant(kPaint, "joint.toml", "r_shoulder_yaw = 30.0", "r_shoulder_yew = 30.0");
  e = error_of([&] { SimbodySimulator s(kUrdf, joint); });
  EXPECT_NE(e.find("joint 'r_shoulder_yew' is not a movable joint"), std::string::npos) << e;
  EXPECT_NE(e.find("r_shoulder_yaw"), std::string::npos) << e;  // lists the joints

  const auto link = variant(kPaint, "link.toml", "link = \"r_wrist_pitch_link\"", "link = \"r_hand\"");
  e = error_of([&] { SimbodySimulator s(kUrdf, link); });
  EXPECT_NE(e.find("link 'r_hand' is not in the robot model"), std::string::npos) << e;

  const auto bound = variant(kPaint, "bound.toml", "upper_deg = [15.0, 15.0, 100.0]", "upper_deg = [100.0, 15.0, 100.0]");
  e = error_of([&] { SimbodySimulator s(kUrdf, bound); });
  EXPECT_NE(e.find("'r_shoulder_pitch' range [-45, 100] deg"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the joint's limits"), std::string::npos) << e;

  const auto unknown = variant(kPaint, "unknown.toml", "rows = 8", "rows = 8\ncolumns = 8");
  e = error_of([&] { SimbodySimulator s(kUrdf, unknown); });
  EXPECT_NE(e.find("columns"), std::string::npos) << e;

  SimbodySimulator sim(kUrdf, kPaint);
  std::vector<double> q = sim.joint_positions();
  q[3] = std::nan("");
  e = error_of([&] { sim.move(q); });
  EXPECT_NE(e.find("joint 'r_shoulder_roll' is nan"), std::string::npos) << e;
  e = error_of([&] { sim.move(std::vector<double>(3, 0.0)); });
  EXPECT_NE(e.find("expected 8 joint targets"), std::string::npos) << e;
}

// --- the plugin ----------------------------------------------------------------

TEST(SimbodyPlugin, LoadsThroughThePluginLoader) {
  PluginLoader loader({CGDA_PLUGIN_DIR});
  Config c = Config::parse("model = \"teo/teo.urdf\"\nworld = \"worlds/iron.toml\"\n",
                           (kConfigs / "simulator.toml").string());
  auto sim = loader.create<Simulator>("simbody", c);
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->joint_names().size(), 8u);
  EXPECT_EQ(sim->feature_names().size(), 9u);
  std::vector<double> f(9);
  sim->features(f);
  for (double v : f) EXPECT_TRUE(std::isfinite(v));
  c.check_all_used();
}

// What cgda-view draws of the arm: a link with <visual> shapes as them, in
// the pose the URDF chain gives the link (KinematicChain, computed apart
// from the scene's own walk over the joints); a link without, as a capsule.
TEST(SimbodyScene, VisualShapesStandWhereTheChainPutsTheirLinks) {
  std::string urdf = read(kUrdf);
  const auto add_visual = [&](const std::string& link, const std::string& visual) {
    const std::string open = "<link name=\"" + link + "\">";
    const auto at = urdf.find(open);
    ASSERT_NE(at, std::string::npos) << link;
    urdf.insert(at + open.size(), "\n    <visual>" + visual + "</visual>");
  };
  add_visual("r_elbow_pitch_link",
             R"(<origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><box size="0.06 0.05 0.2"/></geometry>)"
             R"(<material name="m"><color rgba="0.2 0.4 0.6 1"/></material>)");
  add_visual("r_shoulder_roll_link", R"(<geometry><cylinder radius="0.04" length="0.3"/></geometry>)");
  add_visual("r_wrist_pitch_link", R"(<origin xyz="0 0 -0.05"/><geometry><sphere radius="0.03"/></geometry>)");
  std::filesystem::create_directories(kTemp);
  const auto file = kTemp / fmt::format("visuals_{}.urdf", ::getpid());
  std::ofstream(file) << urdf;

  SimbodySimulator sim(file, kPaint, false);
  const SimbodySimulator plain(kUrdf, kPaint, false);
  std::vector<double> q = sim.joint_positions();
  for (std::size_t k = 0; k < q.size(); ++k) q[k] += 0.1 * static_cast<double>(k % 3) - 0.05;
  sim.move(q);
  const Scene scene = sim.scene();
  ASSERT_EQ(scene.visuals.size(), 3u);
  EXPECT_EQ(scene.visuals[0].kind, SceneShape::Kind::cylinder);  // the model's link order: the shoulder first
  EXPECT_EQ(scene.visuals[1].kind, SceneShape::Kind::box);
  EXPECT_EQ(scene.visuals[2].kind, SceneShape::Kind::sphere);
  EXPECT_NEAR(scene.visuals[1].rgb[1], 0.4, 1e-6);  // urdfdom keeps colours as float
  EXPECT_DOUBLE_EQ(scene.visuals[0].half_extents.z(), 0.15);
  EXPECT_DOUBLE_EQ(scene.visuals[1].half_extents.x(), 0.03);
  const Eigen::Isometry3d base(Eigen::Translation3d(sim.world().robot.root_offset));
  const auto chain_pose = [&](const std::string& link, const Eigen::Vector3d& offset) {
    return sim.model().chain(link, Eigen::Isometry3d(Eigen::Translation3d(offset)), base).pose(sim.joint_positions());
  };
  EXPECT_TRUE(scene.visuals[0].pose.isApprox(chain_pose("r_shoulder_roll_link", Eigen::Vector3d::Zero()), 1e-12));
  EXPECT_TRUE(scene.visuals[1].pose.isApprox(chain_pose("r_elbow_pitch_link", {0, 0, -0.1}), 1e-12));
  EXPECT_TRUE(scene.visuals[2].pose.isApprox(chain_pose("r_wrist_pitch_link", {0, 0, -0.05}), 1e-12));
  // Those links are no capsules any more; TEO's own model has none drawn so.
  EXPECT_TRUE(plain.scene().visuals.empty());
  EXPECT_LT(scene.links.size(), plain.scene().links.size());
  for (const SceneLink& l : scene.links)
    EXPECT_TRUE(l.name != "r_elbow_pitch_link" && l.name != "r_shoulder_roll_link" && l.name != "r_wrist_pitch_link")
        << l.name;

  // A visual that cannot be drawn is an error naming the file and the link.
  std::string broken = read(kUrdf);
  broken.insert(broken.find("<link name=\"r_elbow_pitch_link\">") + 32,
                R"(<visual><geometry><cylinder radius="-0.04" length="0.3"/></geometry></visual>)");
  const auto bad = kTemp / fmt::format("bad_visual_{}.urdf", ::getpid());
  std::ofstream(bad) << broken;
  const std::string e = error_of([&] { SimbodySimulator s(bad, kPaint, false); });
  EXPECT_NE(e.find(bad.string() + ": link 'r_elbow_pitch_link': <visual> <cylinder> radius and length must be finite "
                   "and > 0 [m], found -0.04 and 0.3"),
            std::string::npos)
      << e;
  std::filesystem::remove(file);
  std::filesystem::remove(bad);
}

}  // namespace
}  // namespace cgda::sim
