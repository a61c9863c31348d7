// A plan never sends the arm through the world, end to end through the
// Host library. A box put where the reach run's tool went: OET goes around
// it or stops, and no executed path enters it. A box across the path that
// geometric imitation (which knows no world) would take: the host refuses
// the move, the arm holds, and the run says why. Each executed path is
// checked apart from the mind's check: the capsules scene() draws, sampled
// densely along the straight joint-space path the robot follows.
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/host.h"
#include "test_files.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

struct Box {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double half = 0;
};

// The reach world with a box added.
std::string world_with(const fs::path& base, const Box& box) {
  return test::read_file(base) + fmt::format("\n[[objects]]\ntype = \"rigid_box\"\nname = \"box\"\nxyz = [{}, {}, {}]\n"
                                             "size_m = [{}, {}, {}]\n",
                                             box.centre.x(), box.centre.y(), box.centre.z(), 2 * box.half,
                                             2 * box.half, 2 * box.half);
}

// How deep the robot's drawn capsules go into `box` along the executed
// path of `report` (from the mind's initial joints, move after move), the
// deepest over 101 points of each move and 21 of each capsule; negative:
// the clearance it kept.
double deepest(const Host& host, const RunReport& report, const Box& box) {
  MentalExecution mind = host.mind();
  Simulator& sim = mind.simulator();
  std::vector<double> from = sim.joint_positions();
  double least = 1e9;
  for (const StepRecord& step : report.steps) {
    const std::vector<double>& to = step.move.joints_rad;
    for (int i = 0; i <= 100; ++i) {
      SensorData d;
      d.joint_names = sim.joint_names();
      for (std::size_t k = 0; k < from.size(); ++k) d.joint_positions.push_back(from[k] + (to[k] - from[k]) * i / 100.0);
      sim.sync(d);
      for (const SceneLink& l : sim.scene().links)
        for (int j = 0; j <= 20; ++j) {
          const Eigen::Vector3d p = l.a + (l.b - l.a) * (j / 20.0) - box.centre;
          least = std::min(least,
                           (p.cwiseAbs() - Eigen::Vector3d::Constant(box.half)).cwiseMax(0.0).norm() - l.radius);
        }
    }
    from = to;
  }
  return -least;
}

class ReachBox : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(ReachBox, OetGoesAroundABoxWhereTheToolWentOrStopsAndNeverEntersIt) {
  test::TempDir dir;
  HostOptions options;
  options.seed = GetParam();
  Host free = Host::from_config(kConfigs / "reach.toml", options);
  const RunReport r0 = free.run();
  ASSERT_TRUE(r0.complete);
  ASSERT_GE(r0.steps.size(), 6u);
  // The box: half-way between goals 8 and 9, 7 cm apart (features: the tool's x y z).
  Box box{(free.model().goals.row(7) + free.model().goals.row(8)).transpose() / 2, 0.015};
  ASSERT_GT(deepest(free, r0, box), 0.01) << "the box stands where the free run went";

  const fs::path world = dir.write("reach-box.toml", world_with(kConfigs / "worlds/reach.toml", box));
  options.overrides = {fmt::format("simulator.world=\"{}\"", world.string()),
                       fmt::format("robot.simulator.world=\"{}\"", world.string())};
  Host host = Host::from_config(kConfigs / "reach.toml", options);
  std::string error;
  try {
    host.run();
  } catch (const Error& e) {
    error = e.what();
  }
  const RunReport& r = host.report();
  EXPECT_LT(deepest(host, r, box), 0.002) << "an executed path entered the box";
  if (r.complete) {
    EXPECT_GE(r.goals_reached, r0.goals_reached - 1) << "gone around the box";
  } else {
    EXPECT_NE(error.find("not sent"), std::string::npos) << error;
    EXPECT_NE(error.find("'box'"), std::string::npos) << error;
  }
  // The run differs from the free one: the box changed the plan.
  bool differs = r.steps.size() != r0.steps.size();
  for (std::size_t k = 0; !differs && k < r.steps.size(); ++k) differs = r.steps[k].move.joints_rad != r0.steps[k].move.joints_rad;
  EXPECT_TRUE(differs);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ReachBox, ::testing::Values(1, 2, 3));

// Genes bounded to one degree about an arm whose tool stands in a box:
// every candidate is infeasible, OET says so and sends nothing.
TEST(ReachBox, OetWithNoFeasibleMoveStopsAndSendsNothing) {
  test::TempDir dir;
  Host free = Host::from_config(kConfigs / "reach.toml");
  MentalExecution mind = free.mind();
  SensorData d;
  d.joint_names = mind.simulator().joint_names();
  d.joint_positions = mind.simulator().joint_positions();
  const Eigen::Vector3d start = mind.simulator().scene().tool;
  for (const auto& [joint, deg] : {std::pair{2, 10.0}, {3, 10.0}, {5, 90.0}})
    d.joint_positions[static_cast<std::size_t>(joint)] = deg * M_PI / 180;  // genes -10, -10, 90
  mind.simulator().sync(d);
  const Box box{mind.simulator().scene().tool, 0.03};
  ASSERT_GT((box.centre - start).norm(), 0.2);

  const fs::path world = dir.write("reach-box.toml", world_with(kConfigs / "worlds/reach.toml", box));
  HostOptions options;
  options.overrides = {fmt::format("simulator.world=\"{}\"", world.string()),
                       fmt::format("robot.simulator.world=\"{}\"", world.string()),
                       "strategy.oet.max_move_deg=360",
                       "genes.joints[0].lower_deg=-10.5", "genes.joints[0].upper_deg=-9.5",
                       "genes.joints[1].lower_deg=-10.5", "genes.joints[1].upper_deg=-9.5",
                       "genes.joints[2].lower_deg=89.5", "genes.joints[2].upper_deg=90.5"};
  Host host = Host::from_config(kConfigs / "reach.toml", options);
  const std::string error = test::error_of([&] { host.run(); });
  EXPECT_EQ(error.rfind("oet: step 1 (towards goal ", 0), 0u) << error;
  EXPECT_NE(error.find("candidate moves takes the arm into the world in the mind, so there is no feasible move to "
                       "send"),
            std::string::npos)
      << error;
  EXPECT_FALSE(host.report().complete);
  EXPECT_TRUE(host.report().steps.empty());
  EXPECT_GT(host.report().evaluations, 0);
}

// Geometric imitation plans by inverse kinematics and knows no world: the
// host's own check is what keeps its move through a box from being sent.
TEST(IronGmrBox, TheHostSendsNoMoveIntoTheWorldWhicheverStrategyChoseIt) {
  test::TempDir dir;
  Host free = Host::from_config(kConfigs / "iron-gmr.toml");
  const RunReport r0 = free.run();
  ASSERT_TRUE(r0.complete);
  ASSERT_GE(r0.steps.size(), 5u);
  // The box: where the tool is half-way through the move that takes it
  // farthest from where it started.
  MentalExecution mind = free.mind();
  Simulator& sim = mind.simulator();
  const Eigen::Vector3d start = sim.scene().tool;
  Box box{start, 0.02};
  std::size_t move = 0;
  for (std::size_t k = 1; k < r0.steps.size(); ++k) {
    SensorData d;
    d.joint_names = sim.joint_names();
    for (std::size_t i = 0; i < d.joint_names.size(); ++i)
      d.joint_positions.push_back((r0.steps[k - 1].move.joints_rad[i] + r0.steps[k].move.joints_rad[i]) / 2);
    sim.sync(d);
    if ((sim.scene().tool - start).norm() > (box.centre - start).norm()) box.centre = sim.scene().tool, move = k + 1;
  }
  ASSERT_GT((box.centre - start).norm(), 0.08);
  ASSERT_GT(deepest(free, r0, box), 0.01) << "the box stands where the free run went";

  const fs::path world = dir.write("iron-box.toml", world_with(kConfigs / "worlds/iron.toml", box));
  HostOptions options;
  options.overrides = {fmt::format("simulator.world=\"{}\"", world.string()),
                       fmt::format("robot.simulator.world=\"{}\"", world.string())};
  Host host = Host::from_config(kConfigs / "iron-gmr.toml", options);
  const std::string error = test::error_of([&] { host.run(); });
  const RunReport& r = host.report();
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.error, error);
  // The move that would enter the box, named, and nothing of it sent.
  const std::string expected = fmt::format("motor execution {} (goal ", r.steps.size() + 1);
  EXPECT_EQ(error.rfind(expected, 0), 0u) << error;
  EXPECT_NE(error.find("not sent: in the mind, its path takes link 'tool' into object 'box'"), std::string::npos)
      << error;
  EXPECT_NE(error.find("the arm holds where it is"), std::string::npos) << error;
  EXPECT_GE(r.steps.size(), 1u);
  EXPECT_LT(r.steps.size(), move) << "the move through the box is move " << move;
  EXPECT_LT(deepest(host, r, box), 0.002) << "an executed path entered the box";
}

}  // namespace
}  // namespace cgda
