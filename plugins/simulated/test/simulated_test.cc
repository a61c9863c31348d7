#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "simulated_robot.h"

namespace cgda::simulated {
namespace {

using ::testing::HasSubstr;

const std::string kTestPlugins = std::string(CGDA_BINARY_DIR) + "/lib/cgda/test-plugins";

// The robot's table: the toy world from the test-only plugin folder.
Config robot_config(const std::string& extra = {}) {
  const std::string head =
      "plugin_paths = [\"" + kTestPlugins + "\"]\n[simulator]\nplugin = \"toy\"\ncells = 10\n";
  return Config::parse(head + extra, "robot.toml");
}

double painted(const SensorData& s) {
  double sum = 0;
  for (double c : s.world.at("painted_cells")) sum += c;
  return sum;
}

TEST(SimulatedRobot, LoadsItsOwnWorldThroughThePluginLoader) {
  const PluginLoader loader({CGDA_PLUGIN_DIR});
  auto config = robot_config();
  const auto robot = loader.create<Robot>("simulated", config);
  EXPECT_THAT(robot->joint_names(), ::testing::ElementsAre("q0", "q1"));
  const std::vector<double> target = {0.5, 1.0};
  robot->execute(target, 0);
  const auto sensed = robot->perceive();
  EXPECT_THAT(sensed.joint_positions, ::testing::ElementsAre(0.5, 1.0));
  EXPECT_GT(painted(sensed), 0.0);  // the brush went down along the path
  config.check_all_used();          // every key was read
  // Another robot from the same config is another world.
  const auto other = loader.create<Robot>("simulated", robot_config());
  EXPECT_THAT(other->perceive().joint_positions, ::testing::ElementsAre(0.0, 0.0));
}

TEST(SimulatedRobot, AppliesInterventionsAfterTheirStep) {
  SimulatedRobot robot(robot_config(R"(
[[interventions]]
after_step = 2
what = "paint_cells"
cells = [7, 8, 9]
[[interventions]]
after_step = 1
what = "push_joint"
joint = "q0"
delta_deg = 10
)"));
  const std::vector<double> stay = {0.0, 0.0};
  testing::internal::CaptureStderr();
  robot.execute(stay, 0);
  const std::string log1 = testing::internal::GetCapturedStderr();
  EXPECT_THAT(log1, HasSubstr("push_joint"));
  EXPECT_THAT(log1, HasSubstr("after motor execution 1"));
  EXPECT_NEAR(robot.perceive().joint_positions[0], 10 * std::numbers::pi / 180, 1e-12);
  EXPECT_EQ(painted(robot.perceive()), 0.0);
  testing::internal::CaptureStderr();
  robot.execute(stay, 0);
  EXPECT_THAT(testing::internal::GetCapturedStderr(), HasSubstr("paint_cells"));
  EXPECT_EQ(painted(robot.perceive()), 3.0);
  robot.execute(stay, 0);  // each intervention happens once
  EXPECT_EQ(painted(robot.perceive()), 3.0);
  EXPECT_EQ(robot.motor_executions(), 3);
}

// after_step = k is after the host's move k, by the number the host gives,
// not by how many moves this robot happened to see.
TEST(SimulatedRobot, KeysInterventionsOnTheHostsMoveNumber) {
  SimulatedRobot robot(robot_config(R"(
[[interventions]]
after_step = 1
what = "paint_cells"
cells = [1]
[[interventions]]
after_step = 3
what = "paint_cells"
cells = [7, 8]
)"));
  const std::vector<double> stay = {0.0, 0.0};
  testing::internal::CaptureStderr();
  robot.execute(stay, 3);  // the first move this robot sees is the host's third
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_THAT(log, HasSubstr("after motor execution 3"));
  EXPECT_EQ(painted(robot.perceive()), 2.0);  // cells 7 and 8, not cell 1
  robot.execute(stay, 4);
  EXPECT_EQ(painted(robot.perceive()), 2.0);
  EXPECT_EQ(robot.motor_executions(), 2);
}

TEST(SimulatedRobot, AppliesTimedInterventionsWhenDue) {
  SimulatedRobot robot(robot_config("[[interventions]]\nat_time_s = 0\nwhat = \"paint_cells\"\ncells = [0]\n"
                                    "[[interventions]]\nat_time_s = 100000\nwhat = \"paint_cells\"\ncells = [1]\n"));
  testing::internal::CaptureStderr();
  EXPECT_EQ(painted(robot.perceive()), 1.0);  // due at once, the other one not for a day
  EXPECT_THAT(testing::internal::GetCapturedStderr(), HasSubstr("at "));
}

TEST(SimulatedRobot, BadInterventionsFailAtStartUp) {
  const auto expect_error = [](const std::string& toml, const std::string& what) {
    try {
      SimulatedRobot robot(robot_config(toml));
      FAIL() << toml;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(what)) << toml;
      EXPECT_THAT(e.what(), HasSubstr("robot.toml")) << toml;
    }
  };
  expect_error("[[interventions]]\nafter_step = 1\nwhat = \"paint_walls\"\n", "paint_walls");
  expect_error("[[interventions]]\nwhat = \"paint_cells\"\ncells = [1]\n", "found neither");
  expect_error("[[interventions]]\nafter_step = 1\nat_time_s = 2\nwhat = \"paint_cells\"\ncells = [1]\n",
               "found both");
  expect_error("[[interventions]]\nafter_step = 0\nwhat = \"paint_cells\"\ncells = [1]\n", "after_step");
  expect_error("[[interventions]]\nafter_step = 1\nwhat = \"paint_cells\"\ncells = [99]\n", "cells");
  // A misspelt parameter is an unread key, which the host reports.
  auto config = robot_config("[[interventions]]\nafter_step = 1\nwhat = \"paint_cells\"\ncells = [1]\ncelsl = 2\n");
  SimulatedRobot robot(config);
  try {
    config.check_all_used();
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("celsl"));
  }
}

// hold(): the world stays where it is and every later move is refused,
// saying why (the host's orderly stop).
TEST(SimulatedRobot, AHeldRobotRefusesToMove) {
  SimulatedRobot robot(robot_config());
  const std::vector<double> first = {0.5, 1.0}, second = {0.2, 0.1};
  robot.execute(first, 0);
  robot.hold();
  robot.hold();  // again: harmless
  try {
    robot.execute(second, 0);
    FAIL() << "expected a held robot to refuse a move";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("motor execution stopped"));
  }
  EXPECT_THAT(robot.perceive().joint_positions, ::testing::ElementsAre(0.5, 1.0));
  EXPECT_EQ(robot.motor_executions(), 1);
}

TEST(SimulatedRobot, RejectsBadTargetsAndAMissingSimulator) {
  SimulatedRobot robot(robot_config());
  EXPECT_THROW(robot.execute(std::vector<double>{1.0}, 0), Error);
  EXPECT_THROW(robot.execute(std::vector<double>{1.0, std::nan("")}, 0), Error);
  try {
    SimulatedRobot none(Config::parse("[simulator]\nplugin = \"no_such_sim\"\n", "robot.toml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_sim"));
  }
  EXPECT_THROW(SimulatedRobot(Config::parse("", "robot.toml")), Error);  // no [simulator]
}

}  // namespace
}  // namespace cgda::simulated

// OET against the simulated robot, the way the host wires them: the mental
// world is a toy of its own, the real one is the robot's, and a scripted
// intervention (someone paints most of the wall after the first move) comes
// from the robot's config.
#include "online_evolved_trajectories.h"
#include "steady_state_tournament.h"
#include "toy_simulator.h"

namespace cgda::simulated {
namespace {

TEST(SimulatedRobot, OetAdaptsToAScriptedIntervention) {
  SimulatedRobot robot(robot_config("[[interventions]]\nafter_step = 1\nwhat = \"paint_cells\"\n"
                                    "cells = [0, 1, 2, 3, 4, 5, 6, 7]\n"));
  ActionModel model;
  model.feature_names = {"painted"};
  model.goals.resize(5, 1);
  model.goals << 20, 40, 60, 80, 100;
  const GeneMap genes({GeneJoint{"q0", 1, 0, -15, 100}, GeneJoint{"q1", 1, 0, -15, 100}}, {"q0", "q1"}, {0, 0});
  sst::SteadyStateTournament optimizer{sst::Parameters{}};
  const auto toy_config = Config::parse("cells = 10", "mental.toml");
  const auto perceive = [&] {
    Perception p{robot.perceive(), Eigen::VectorXd(1)};
    toy::ToySimulator view(toy_config);  // features of the sensed world, as a feature plugin would
    view.sync(p.sensors);
    std::vector<double> raw(3);  // x, y, painted
    view.features(raw);
    p.features[0] = raw[2];
    return p;
  };
  std::vector<Move> moves;
  Context context;
  context.model = &model;
  context.scales = Eigen::VectorXd::Ones(1);
  context.genes = &genes;
  context.optimizer = &optimizer;
  context.seed = 3;
  context.mental = [&] {
    return std::make_unique<MentalExecution>(std::make_shared<toy::ToySimulator>(toy_config), model.feature_names);
  };
  context.perceive = perceive;
  context.execute = [&](const Move& m) {
    moves.push_back(m);
    robot.execute(m.joints_rad, 0);
    return perceive();
  };
  testing::internal::CaptureStderr();
  oet::OnlineEvolvedTrajectories(Config::parse("", "strategy.toml")).run(context);
  EXPECT_THAT(testing::internal::GetCapturedStderr(), HasSubstr("paint_cells"));
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_EQ(moves[0].goal, 1);
  EXPECT_EQ(moves[1].goal, 4);  // 80 % painted by someone else: X_2, X_3 skipped
  EXPECT_EQ(perceive().features[0], 100.0);
}

}  // namespace
}  // namespace cgda::simulated
