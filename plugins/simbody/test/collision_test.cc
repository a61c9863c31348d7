// The robot's links against the world's solids in the mind
// (link_collisions.h): distances computed by hand, a move into a box found
// and named, a box met only between a path's ends found too, the tool
// allowed on what it works on and nothing else, a world whose box stands
// in the arm at the start refused, and the check against a brute-force one
// of its own (the drawn capsules of scene(), sampled densely along random
// paths).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>

#include "arm_pose.h"
#include "cgda/error.h"
#include "link_collisions.h"
#include "simbody_simulator.h"
#include "test_files.h"

namespace cgda::sim {
namespace {

using test::arm;
using test::kDeg;
const std::filesystem::path kUrdf = std::filesystem::path(CGDA_SOURCE_DIR) / "configs/teo/teo.urdf";

// The reach world's arm and tool (configs/worlds/reach.toml), and `objects`.
std::string world_text(const std::string& objects) {
  return "[robot]\n"
         "initial_deg = { r_shoulder_pitch = -5.1, r_shoulder_roll = -31.2, r_shoulder_yaw = 30.0, "
         "r_elbow_pitch = 55.0, r_wrist_yaw = 45.0 }\n"
         "[tool]\nlink = \"r_wrist_pitch_link\"\nxyz = [0.0, 0.0, -0.12]\n" +
         objects;
}

std::string box_at(const Eigen::Vector3d& c, double size, bool tool_contact = false) {
  return fmt::format("[[objects]]\ntype = \"rigid_box\"\nname = \"box\"\nxyz = [{}, {}, {}]\nsize_m = [{}, {}, {}]\n{}",
                     c.x(), c.y(), c.z(), size, size, size, tool_contact ? "tool_contact = true\n" : "");
}

// The capsule scene() draws for `link` at joints q.
std::pair<Eigen::Vector3d, Eigen::Vector3d> drawn(SimbodySimulator& sim, const std::vector<double>& q,
                                                  const std::string& link) {
  SensorData d;
  d.joint_names = sim.joint_names();
  d.joint_positions = q;
  sim.sync(d);
  for (const SceneLink& l : sim.scene().links)
    if (l.name == link) return {l.a, l.b};
  ADD_FAILURE() << "no drawn link " << link;
  return {};
}

std::vector<double> lerp(const std::vector<double>& a, const std::vector<double>& b, double s) {
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] + s * (b[i] - a[i]);
  return out;
}

TEST(SegmentDistance, IsTheDistanceToEachSolidsSurface) {
  Solid plane;
  plane.shape = ContactSurface::Shape::half_space;
  EXPECT_NEAR(segment_distance(plane, {0, 0, 1}, {1, 0, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(segment_distance(plane, {0, 0, 1}, {1, 0, -0.25}), -0.25, 1e-12);  // inside: negative
  plane.pose = Eigen::Translation3d(0, 0, 0.2) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());  // normal +x
  EXPECT_NEAR(segment_distance(plane, {1, 5, 5}, {0.5, -5, 2}), 0.5, 1e-12);

  Solid ball;
  ball.shape = ContactSurface::Shape::sphere;
  ball.radius = 0.1;
  ball.pose = Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3));
  EXPECT_NEAR(segment_distance(ball, {0, 2.3, 3}, {2, 2.3, 3}), 0.2, 1e-12);
  EXPECT_NEAR(segment_distance(ball, {1, 2.5, 3}, {1, 2.5, 3}), 0.4, 1e-12);  // a point
  EXPECT_NEAR(segment_distance(ball, {1.3, 2, 3}, {2, 2, 3}), 0.2, 1e-12);     // its near end
  EXPECT_EQ(segment_distance(ball, {0, 2, 3}, {2, 2, 3}), 0);                  // through it

  Solid box;
  box.shape = ContactSurface::Shape::box;
  box.half_extents = {0.1, 0.2, 0.3};
  EXPECT_NEAR(segment_distance(box, {0.5, -1, 0}, {0.5, 1, 0}), 0.4, 1e-7);              // beside a face
  EXPECT_NEAR(segment_distance(box, {0.4, 0.6, 0.7}, {0.4, 0.6, 2}), std::sqrt(0.41), 1e-7);  // off a corner
  EXPECT_NEAR(segment_distance(box, {0.3, 0.5, -1}, {0.3, 0.5, 1}), std::sqrt(0.13), 1e-7);   // along an edge
  EXPECT_NEAR(segment_distance(box, {0.5, -1, 1.3}, {0.5, 1, -0.7}), 0.4, 1e-7);          // crossing past a face
  EXPECT_EQ(segment_distance(box, {-1, 0, 0}, {1, 0.1, 0}), 0);                           // through it
  EXPECT_EQ(segment_distance(box, {0, 0, 0}, {0.01, 0, 0}), 0);                           // inside it
  // Turned a quarter about z and moved: its 0.2 m side now lies along x.
  box.pose = Eigen::Translation3d(1, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(segment_distance(box, {1.5, -1, 0}, {1.5, 1, 0}), 0.3, 1e-7);
  EXPECT_NEAR(segment_distance(box, {0, 0.5, 0}, {2, 0.5, 0}), 0.4, 1e-7);
}

class ReachWorld : public ::testing::Test {
 protected:
  std::filesystem::path world(const std::string& objects) { return dir_.write("world.toml", world_text(objects)); }
  cgda::test::TempDir dir_;
};

TEST_F(ReachWorld, AMoveIntoABoxIsInfeasibleAndSaysWhichLinkAndObject) {
  SimbodySimulator free(kUrdf, world(""));
  const std::vector<double> q0 = free.joint_positions(), q1 = arm(free, 30, 40, 60), q2 = arm(free, -10, 10, 20);
  free.move(q1);
  const Eigen::Vector3d tip = free.tool_position();
  const auto forearm = drawn(free, q1, "r_wrist_yaw_link");

  // A box where the tool ends.
  SimbodySimulator sim(kUrdf, world(box_at(tip, 0.08)));
  EXPECT_FALSE(sim.collision());
  sim.move(q2);
  EXPECT_FALSE(sim.collision()) << "a move away from the box";
  sim.reset();
  sim.move(q1);
  std::optional<Collision> c = sim.collision();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->link, "tool");
  EXPECT_EQ(c->object, "box");
  EXPECT_GE(c->depth_m, 0);
  ASSERT_EQ(c->joints.size(), q0.size());
  EXPECT_GT(c->joints[2], q0[2]);  // on the way, not past its end
  EXPECT_LE(c->joints[2], q1[2] + 1e-12);
  // It stays until the state is set again, and goes with a copy of it.
  sim.move(q2);
  EXPECT_TRUE(sim.collision());
  SimbodySimulator copy(kUrdf, world(box_at(tip, 0.08)));
  ASSERT_TRUE(copy.copy_state_from(sim));
  EXPECT_TRUE(copy.collision());
  EXPECT_TRUE(sim.clone()->collision());
  sim.reset();
  EXPECT_FALSE(sim.collision());
  sim.move(q1);
  SensorData perceived;
  perceived.joint_names = sim.joint_names();
  perceived.joint_positions = q0;
  sim.sync(perceived);
  EXPECT_FALSE(sim.collision()) << "sync sets the state";

  // A box where the forearm ends, 10 cm and more from the tool.
  const Eigen::Vector3d mid = (forearm.first + forearm.second) / 2;
  ASSERT_GT((mid - tip).norm(), 0.1);
  SimbodySimulator elbow(kUrdf, world(box_at(mid, 0.05)));
  elbow.move(q1);
  c = elbow.collision();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->link, "r_wrist_yaw_link");
  EXPECT_EQ(c->object, "box");
}

TEST_F(ReachWorld, ABoxMetOnlyBetweenThePathsEndsIsFound) {
  SimbodySimulator free(kUrdf, world(""));
  const std::vector<double> q0 = free.joint_positions();
  free.move(arm(free, -40, -60, 10));
  const std::vector<double> q1 = free.joint_positions();  // within the joints' limits
  free.reset();
  const Eigen::Vector3d start = free.tool_position();
  free.move(lerp(q0, q1, 0.5));
  const Eigen::Vector3d half_way = free.tool_position();
  free.move(q1);
  const Eigen::Vector3d end = free.tool_position();
  ASSERT_GT((half_way - start).norm(), 0.15);
  ASSERT_GT((half_way - end).norm(), 0.15);

  SimbodySimulator sim(kUrdf, world(box_at(half_way, 0.04)));
  sim.move(q1);
  const std::optional<Collision> c = sim.collision();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->link, "tool");
  // Where it met the box: on the way in, before the half-way point.
  const double s = (c->joints[2] - q0[2]) / (q1[2] - q0[2]);
  EXPECT_GT(s, 0.2);
  EXPECT_LE(s, 0.5 + 1e-9);
}

TEST_F(ReachWorld, TheToolMayTouchWhatItWorksOnAndTheLinksNothing) {
  SimbodySimulator free(kUrdf, world(""));
  const std::vector<double> q1 = arm(free, 30, 40, 60);
  free.move(q1);
  const Eigen::Vector3d tip = free.tool_position();
  const auto forearm = drawn(free, q1, "r_wrist_yaw_link");

  SimbodySimulator worked(kUrdf, world(box_at(tip, 0.08, true)));
  worked.move(q1);
  EXPECT_FALSE(worked.collision()) << "the tool on a box it works on";
  SimbodySimulator elbow(kUrdf, world(box_at((forearm.first + forearm.second) / 2, 0.05, true)));
  elbow.move(q1);
  ASSERT_TRUE(elbow.collision()) << "a link on a box the tool works on";
  EXPECT_EQ(elbow.collision()->link, "r_wrist_yaw_link");
}

TEST_F(ReachWorld, ABoxInTheArmAtItsStartIsRefusedAtLoad) {
  SimbodySimulator free(kUrdf, world(""));
  const std::string e = cgda::test::error_of([&] { SimbodySimulator(kUrdf, world(box_at(free.tool_position(), 0.05))); });
  EXPECT_NE(e.find("world.toml: at the start, link 'tool' of the robot is inside object 'box' (rigid_box)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("robot.initial_deg"), std::string::npos) << e;
}

// The shipped worlds' wall and board: the arm at work never meets them with
// a link (the paint and iron runs keep their results), and a forearm
// lowered through the board does.
TEST(ShippedWorlds, TheBoardStopsAForearmAndTheToolWorksOnIt) {
  const std::filesystem::path worlds = std::filesystem::path(CGDA_SOURCE_DIR) / "configs/worlds";
  SimbodySimulator iron(kUrdf, worlds / "iron.toml");
  const std::vector<double> pressing = arm(iron, -5.1, -31.2, 55.0), reaching = arm(iron, -5.1, -31.2, 0.0);
  iron.move(pressing);  // where it starts to iron
  EXPECT_FALSE(iron.collision());
  iron.move(reaching);
  EXPECT_FALSE(iron.collision());
  // The board raised 0.25 m, its top 11 cm above the waist's joint.
  SensorData raised;
  raised.joint_names = iron.joint_names();
  raised.joint_positions = pressing;
  raised.world["board_offset_m"] = {0.25};
  iron.sync(raised);
  iron.move(pressing);
  ASSERT_TRUE(iron.collision());
  EXPECT_EQ(iron.collision()->object, "board");
  EXPECT_EQ(iron.collision()->link, "waist_yaw_link");
  raised.world["board_offset_m"] = {0.0};
  iron.sync(raised);
  iron.move(reaching);
  EXPECT_FALSE(iron.collision());

  SimbodySimulator paint(kUrdf, worlds / "paint.toml");
  paint.move(arm(paint, -30, -30, 100));  // the brush through the wall
  EXPECT_FALSE(paint.collision());
}

// The check against one written apart from it: scene()'s capsules, each
// sampled at 21 points, at 101 points of each path, against the box's
// distance in its own frame. What the brute force finds deeper than 2 mm
// the check finds, and what the check finds the brute force finds within
// 2 mm of touching.
TEST_F(ReachWorld, AgreesWithABruteForceCheckOnRandomPaths) {
  SimbodySimulator free(kUrdf, world(""));
  free.move(arm(free, 10, 10, 90));  // 37 cm from the tool's start
  const Eigen::Vector3d centre = free.tool_position();
  const double half = 0.08;
  SimbodySimulator sim(kUrdf, world(box_at(centre, 2 * half)));
  SimbodySimulator probe(kUrdf, world(""));
  const std::vector<double> q0 = sim.joint_positions();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> sp(-45, 15), sr(-70, 15), ep(-10, 100);
  int met = 0, clear = 0;
  for (int k = 0; k < 150; ++k) {
    probe.reset();
    probe.move(arm(sim, sp(rng), sr(rng), ep(rng)));
    const std::vector<double> q1 = probe.joint_positions();  // within the joints' limits
    double least = 1e9;  // the brute force's smallest clearance
    for (int i = 0; i <= 100; ++i) {
      SensorData d;
      d.joint_names = probe.joint_names();
      d.joint_positions = lerp(q0, q1, i / 100.0);
      probe.sync(d);
      for (const SceneLink& l : probe.scene().links)
        for (int j = 0; j <= 20; ++j) {
          const Eigen::Vector3d p = l.a + (l.b - l.a) * (j / 20.0) - centre;
          least = std::min(least, (p.cwiseAbs() - Eigen::Vector3d::Constant(half)).cwiseMax(0.0).norm() - l.radius);
        }
    }
    sim.reset();
    sim.move(q1);
    const bool found = sim.collision().has_value();
    if (least < -0.002) {
      EXPECT_TRUE(found) << "path " << k << ": the brute force is " << -least << " m inside";
    }
    if (found) {
      EXPECT_LT(least, 0.002) << "path " << k << ": found, where the brute force stays " << least << " m clear";
    }
    (found ? met : clear) += 1;
  }
  EXPECT_GT(met, 10);
  EXPECT_GT(clear, 10);
}

// A link's <collision> shapes stand for it: a sphere half a metre out on a
// one-joint arm meets a box that the chain's capsule never comes near.
TEST(UrdfCollision, ALinksOwnShapesAreWhatIsKeptOut) {
  cgda::test::TempDir dir;
  const std::string inertial =
      "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>"
      "</inertial>";
  const auto urdf = dir.write("arm.urdf",
                              "<robot name=\"one\"><link name=\"base\">" + inertial +
                                  "</link><link name=\"arm\">" + inertial +
                                  "<collision><origin xyz=\"0.5 0 0\"/><geometry><sphere radius=\"0.05\"/></geometry>"
                                  "</collision></link><link name=\"hand\">" + inertial +
                                  "</link><joint name=\"turn\" type=\"revolute\"><parent link=\"base\"/><child "
                                  "link=\"arm\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" "
                                  "velocity=\"1\"/></joint><joint name=\"wrist\" type=\"fixed\"><parent "
                                  "link=\"arm\"/><child link=\"hand\"/><origin xyz=\"0 0 0.1\"/></joint></robot>");
  const auto w = dir.write("w.toml", "[tool]\nlink = \"hand\"\n" + box_at({0, 0.5, 0}, 0.1));
  SimbodySimulator sim(urdf, w);
  sim.move(std::vector<double>{M_PI / 4});
  EXPECT_FALSE(sim.collision());
  sim.move(std::vector<double>{M_PI / 2});
  ASSERT_TRUE(sim.collision());
  EXPECT_EQ(sim.collision()->link, "arm");
  EXPECT_NEAR(sim.collision()->joints[0], M_PI / 2 - std::asin(0.1 / 0.5) + 0.0, 0.12);
}

}  // namespace
}  // namespace cgda::sim
