// RobotLink: the one reading of a [robot] table that the dds_robot driver
// (and teo), cgda-world and cgda-record share (names, parts, topics,
// sensors), its readers' defaults, and its errors, which name the file, the
// line and the key.
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/dds/robot_table.h"
#include "cgda/error.h"

namespace cgda::dds {
namespace {

using testing::AllOf;
using testing::HasSubstr;

constexpr const char* kTwoParts = R"(
[[parts]]
name = "trunk"
joints = ["waist_yaw", "waist_pitch"]
[[parts]]
name = "rightArm"
joints = ["r_shoulder_pitch", "r_elbow_pitch"]
lower = [-1.0, 0.0]
)";

// A reader with a default name, so that the errors below are the other keys'.
const RobotLink::Defaults kNamed{.robot = "teo", .wrench_sensor = "", .camera = ""};

std::string error_of(const std::string& toml, const RobotLink::Defaults& defaults = kNamed) {
  try {
    RobotLink::from_config(Config::parse(toml, "robot.toml"), defaults);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(RobotLink, ReadsNamePartsAndTheirTopics) {
  const Config config = Config::parse(std::string("name = \"teo2\"\nwrench = \"jr3\"\n") + kTwoParts, "robot.toml");
  const RobotLink link = RobotLink::from_config(config);
  EXPECT_EQ(link.robot, "teo2");
  ASSERT_EQ(link.parts.size(), 2u);
  EXPECT_EQ(link.parts[0].name, "trunk");
  EXPECT_EQ(link.parts[1].joints, (std::vector<std::string>{"r_shoulder_pitch", "r_elbow_pitch"}));
  EXPECT_EQ(link.parts[1].state_topic, "teo2/rightArm/state");
  EXPECT_EQ(link.parts[1].command_topic, "teo2/rightArm/command");
  EXPECT_EQ(link.wrench_sensor, "jr3");
  EXPECT_EQ(link.wrench_topic, "teo2/jr3/wrench");
  EXPECT_EQ(link.camera, "");  // no default: no camera stream
  EXPECT_EQ(link.image_topic, "");
  EXPECT_EQ(link.joint_names(),
            (std::vector<std::string>{"waist_yaw", "waist_pitch", "r_shoulder_pitch", "r_elbow_pitch"}));
  // The reader's own part keys are left to it, in the part's table.
  EXPECT_EQ(link.parts[1].table.get_numbers("lower"), (std::vector<double>{-1.0, 0.0}));
  EXPECT_NO_THROW(config.check_all_used());
}

TEST(RobotLink, DefaultsAreTheReadersAndAnEmptyNameMeansNoStream) {
  const RobotLink::Defaults world{.robot = "teo", .wrench_sensor = "jr3", .camera = "camera"};
  const RobotLink served = RobotLink::from_config(Config::parse(kTwoParts, "world.toml"), world);
  EXPECT_EQ(served.robot, "teo");
  EXPECT_EQ(served.wrench_topic, "teo/jr3/wrench");
  EXPECT_EQ(served.image_topic, "teo/camera/rgb");
  const RobotLink none =
      RobotLink::from_config(Config::parse(std::string("camera = \"\"\n") + kTwoParts, "world.toml"), world);
  EXPECT_EQ(none.image_topic, "");
  EXPECT_EQ(none.wrench_topic, "teo/jr3/wrench");
}

TEST(RobotLink, ErrorsNameTheFileTheLineAndTheKey) {
  EXPECT_THAT(error_of("name = \"teo\"\n"),
              AllOf(HasSubstr("robot.toml:"), HasSubstr("'parts'"), HasSubstr("expected [[robot.parts]] tables")));
  EXPECT_THAT(error_of("[[parts]]\nname = \"rightArm\"\njoints = []\n"),
              AllOf(HasSubstr("robot.toml:3:"), HasSubstr("parts[0].joints"), HasSubstr("at least one joint")));
  EXPECT_THAT(error_of("[[parts]]\nname = \"right arm\"\njoints = [\"a\"]\n"),
              AllOf(HasSubstr("robot.toml:2:"), HasSubstr("parts[0].name"), HasSubstr("'right arm'")));
  EXPECT_THAT(error_of(std::string("name = \"te/o\"\n") + kTwoParts),
              AllOf(HasSubstr("robot.toml:1:"), HasSubstr("'name'"), HasSubstr("'te/o'")));
  EXPECT_THAT(error_of(std::string("camera = \"head cam\"\n") + kTwoParts),
              AllOf(HasSubstr("robot.toml:1:"), HasSubstr("'camera'"), HasSubstr("the camera name")));
  EXPECT_THAT(error_of(std::string("wrench = \"\"\n") + kTwoParts, {.robot = "teo", .wrench_sensor = "jr3", .camera = ""}),
              "no error");
  EXPECT_THAT(error_of("[[parts]]\nname = \"arm\"\njoints = [\"a\"]\n[[parts]]\nname = \"arm\"\njoints = [\"b\"]\n"),
              AllOf(HasSubstr("parts[1].name"), HasSubstr("body part 'arm' is listed twice")));
  EXPECT_THAT(error_of("[[parts]]\nname = \"arm\"\njoints = [\"a\"]\n[[parts]]\nname = \"leg\"\njoints = [\"a\"]\n"),
              AllOf(HasSubstr("robot.toml:6:"), HasSubstr("parts[1].joints"),
                    HasSubstr("joint 'a' is already in body part 'arm'")));
  EXPECT_THAT(error_of("[[parts]]\nname = \"arm\"\n"), AllOf(HasSubstr("parts[0].joints"), HasSubstr("missing")));
}

// Without a default name (dds_robot's reading), the name is required.
TEST(RobotLink, ANameIsRequiredWhereTheReaderHasNone) {
  EXPECT_THAT(error_of(kTwoParts, {}), AllOf(HasSubstr("robot.toml"), HasSubstr("'name'"),
                                             HasSubstr("expected the robot's name")));
  EXPECT_EQ(RobotLink::from_config(Config::parse(std::string("name = \"arm7\"\n") + kTwoParts, "robot.toml"), {}).robot,
            "arm7");
  EXPECT_EQ(RobotLink::of_plugin("dds_robot")->robot, "");
  EXPECT_EQ(RobotLink::of_plugin("teo")->robot, "teo");
  EXPECT_FALSE(RobotLink::of_plugin("ros2"));
}

}  // namespace
}  // namespace cgda::dds
