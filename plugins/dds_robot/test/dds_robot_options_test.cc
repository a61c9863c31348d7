// The dds_robot driver's options without a robot or a participant: the
// keys it reads (and from which file, line and key an error comes), the
// presets its two registrations fill in ("dds_robot": no robot's defaults,
// its name required; "teo": TEO's settings) and the keys each declares.
// No DDS: nothing here makes a participant (dds_robot_test.cc drives the
// driver against a fake robot).
#include <algorithm>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/dds/robot_table.h"
#include "cgda/error.h"
#include "cgda/plugin.h"
#include "dds_robot.h"

namespace cgda::dds_robot {
namespace {

using testing::AllOf;
using testing::HasSubstr;

// One body part with limits: a table the driver takes but for the name.
constexpr const char* kArm =
    "[[parts]]\nname = \"rightArm\"\njoints = [\"r_shoulder_pitch\", \"r_elbow_pitch\"]\n"
    "lower = [-0.85, -0.86]\nupper = [0.92, 0.85]\n";

std::string error_of(const std::string& toml, const Preset& preset = Preset::generic()) {
  try {
    DdsRobotOptions::from_config(Config::parse(toml, "robot.toml"), preset);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const KeySpec* key_of(const PluginDescription& d, const std::string& name) {
  const auto it = std::find_if(d.keys.begin(), d.keys.end(), [&](const KeySpec& k) { return k.name == name; });
  return it == d.keys.end() ? nullptr : &*it;
}

// dds_robot knows no robot: without `name` the table is refused, naming the
// file, the key and what it is for; nothing else of a robot is assumed.
TEST(DdsRobotOptions, WithoutANameIsAnErrorNamingTheKey) {
  EXPECT_THAT(error_of(kArm), AllOf(HasSubstr("robot.toml"), HasSubstr("'name'"),
                                    HasSubstr("expected the robot's name, the first segment of its topics"),
                                    HasSubstr("found none: a robot on cgda's topics has no default name")));
  const Config config = Config::parse(std::string("name = \"arm7\"\n") + kArm, "robot.toml");
  const DdsRobotOptions o = DdsRobotOptions::from_config(config);
  EXPECT_NO_THROW(config.check_all_used());
  EXPECT_EQ(o.plugin, "dds_robot");
  EXPECT_EQ(o.robot, "arm7");
  EXPECT_EQ(o.wrench_sensor, "");  // no wrench or camera unless named
  EXPECT_EQ(o.camera, "");
  EXPECT_EQ(o.dds.name, "cgda_dds_robot");
  ASSERT_EQ(o.parts.size(), 1u);
  EXPECT_EQ(o.parts[0].name, "rightArm");
  // Options made in code without a name are refused too.
  DdsRobotOptions code = o;
  code.robot.clear();
  EXPECT_THAT([&] { code.check(); },
              testing::ThrowsMessage<Error>(HasSubstr("dds_robot: expected the robot's name")));
}

// teo is the same driver with TEO's settings: name "teo" unless the table
// gives another, its own participant name and its name in every message.
TEST(DdsRobotOptions, TeoPresetDefaultsToTeosSettings) {
  const DdsRobotOptions o = DdsRobotOptions::from_config(Config::parse(kArm, "robot.toml"), Preset::teo());
  EXPECT_EQ(o.plugin, "teo");
  EXPECT_EQ(o.robot, "teo");
  EXPECT_EQ(o.wrench_sensor, "");
  EXPECT_EQ(o.camera, "");
  EXPECT_EQ(o.dds.name, "cgda_teo_driver");
  const DdsRobotOptions other =
      DdsRobotOptions::from_config(Config::parse(std::string("name = \"teo2\"\n") + kArm, "robot.toml"), Preset::teo());
  EXPECT_EQ(other.robot, "teo2");
  EXPECT_THAT(error_of(std::string("max_velocity = -1.0\n") + kArm, Preset::teo()), HasSubstr("max_velocity"));
  EXPECT_THAT([&] {
    DdsRobotOptions code = o;
    code.parts.clear();
    code.check();
  }, testing::ThrowsMessage<Error>(HasSubstr("teo: expected at least one body part")));
}

// The presets' robot-name defaults are RobotLink's, which cgda-record and
// cgda-view --live read a run's [robot] table with: all agree.
TEST(DdsRobotOptions, PresetsAreTheRobotLinkDefaultsTheToolsUse) {
  ASSERT_TRUE(dds::RobotLink::of_plugin("dds_robot").has_value());
  ASSERT_TRUE(dds::RobotLink::of_plugin("teo").has_value());
  EXPECT_EQ(dds::RobotLink::of_plugin("dds_robot")->robot, "");
  EXPECT_EQ(dds::RobotLink::of_plugin("teo")->robot, "teo");
  EXPECT_FALSE(dds::RobotLink::of_plugin("ros2").has_value());
  EXPECT_FALSE(dds::RobotLink::of_plugin("simulated").has_value());
  EXPECT_EQ(Preset::generic().link.robot, dds::RobotLink::of_plugin("dds_robot")->robot);
  EXPECT_EQ(Preset::teo().link.robot, dds::RobotLink::of_plugin("teo")->robot);
}

// What the two plugins declare (cgda-host --describe, docs/config.md):
// the same keys, but dds_robot's `name` is required and teo's is "teo".
TEST(DdsRobotPlugin, BothRegistrationsDeclareTheSameKeysButTheName) {
  const PluginLoader loader({CGDA_PLUGIN_DIR});
  const PluginDescription generic = loader.find(PluginKind::robot, "dds_robot").description;
  const PluginDescription teo = loader.find(PluginKind::robot, "teo").description;
  const KeySpec* name = key_of(generic, "name");
  ASSERT_NE(name, nullptr);
  EXPECT_TRUE(name->required);
  EXPECT_EQ(name->default_value, "");
  EXPECT_THAT(name->doc, HasSubstr("no default"));
  const KeySpec* teo_name = key_of(teo, "name");
  ASSERT_NE(teo_name, nullptr);
  EXPECT_FALSE(teo_name->required);
  EXPECT_EQ(teo_name->default_value, "\"teo\"");
  EXPECT_THAT(generic.summary, HasSubstr("Any robot over cgda's DDS topics"));
  EXPECT_THAT(teo.summary, AllOf(HasSubstr("TEO"), HasSubstr("dds_robot")));
  ASSERT_EQ(generic.keys.size(), teo.keys.size());
  for (std::size_t i = 0; i < generic.keys.size(); ++i) {
    if (generic.keys[i].name == "name") continue;
    EXPECT_EQ(generic.keys[i].name, teo.keys[i].name);
    EXPECT_EQ(generic.keys[i].type, teo.keys[i].type) << generic.keys[i].name;
    EXPECT_EQ(generic.keys[i].default_value, teo.keys[i].default_value) << generic.keys[i].name;
    EXPECT_EQ(generic.keys[i].required, teo.keys[i].required) << generic.keys[i].name;
  }
  // The host checks a table against these: a dds_robot table's keys are
  // teo's, so a config moves from one to the other by its `plugin` alone.
  const Config run = Config::parse(std::string("[robot]\nplugin = \"dds_robot\"\nname = \"teo\"\n") +
                                       "[[robot.parts]]\nname = \"r\"\njoints = [\"a\"]\nlower = [0.0]\nupper = [1.0]\n",
                                   "run.toml");
  EXPECT_NO_THROW(plugin_table(loader, PluginKind::robot, run.section("robot")));
}

// Options made in code are held to the ranges the config keys declare.
DdsRobotOptions in_code() {
  DdsRobotOptions o;
  o.robot = "teo";
  o.parts = {{"rightArm", {"r_shoulder_pitch", "r_elbow_pitch"}, {-0.85, -0.86}, {0.92, 0.85}}};
  return o;
}

TEST(DdsRobotOptions, FromConfigWithLimitsFromTheTeoTable) {
  const auto config = Config::parse(R"(
name = "teo"
max_velocity = 0.4
limits_csv = ")" CGDA_SHARED_DIR R"(/models/teo/joint_limits.csv"
wrench = "jr3"
[dds]
domain = 12
[[parts]]
name = "rightArm"
joints = ["r_shoulder_pitch", "r_elbow_pitch"]
[[parts]]
name = "leftArm"
joints = ["l_elbow_pitch"]
lower = [-0.5]
upper = [0.5]
)",
                                    "robot.toml");
  const auto o = DdsRobotOptions::from_config(config);
  EXPECT_NO_THROW(config.check_all_used());
  EXPECT_EQ(o.robot, "teo");
  EXPECT_DOUBLE_EQ(o.max_velocity, 0.4);
  EXPECT_EQ(o.wrench_sensor, "jr3");
  EXPECT_EQ(o.dds.domain_id, 12);
  ASSERT_EQ(o.parts.size(), 2u);
  EXPECT_NEAR(o.parts[0].lower[0], -0.856083998103219, 1e-15);  // Soft Min of r_shoulder_pitch
  EXPECT_NEAR(o.parts[0].upper[1], 0.85870199198121, 1e-15);    // Soft Max of r_elbow_pitch
  EXPECT_EQ(o.parts[1].lower, std::vector<double>{-0.5});
}

// With `model` (the URDF), no limit may lie beyond the URDF's; parts
// without limits take the URDF's.
TEST(DdsRobotOptions, LimitsAreCheckedAgainstTheUrdf) {
  const std::string model = "model = \"" CGDA_SOURCE_DIR "/configs/teo/teo.urdf\"\n";
  auto message = [&](const std::string& toml) {
    try {
      DdsRobotOptions::from_config(Config::parse(model + toml, "robot.toml"), Preset::teo());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // r_elbow_pitch: the URDF allows [-0.174532925199, 1.74532925199] rad.
  EXPECT_THAT(message("[[parts]]\nname = \"r\"\njoints = [\"r_elbow_pitch\"]\nlower = [-0.1]\nupper = [2.0]\n"),
              AllOf(HasSubstr("robot.toml:6:"), HasSubstr("key 'parts[0].upper[0]': joint 'r_elbow_pitch': upper limit 2 "
                                                          "rad lies beyond the URDF's 1.74532925199 rad")));
  EXPECT_THAT(message("[[parts]]\nname = \"r\"\njoints = [\"r_elbow_pitch\"]\nlower = [-0.2]\nupper = [1.0]\n"),
              HasSubstr("key 'parts[0].lower[0]': joint 'r_elbow_pitch': lower limit -0.2 rad"));
  // TEO's joint_limits.csv is in other axes: its r_shoulder_pitch exceeds the URDF's.
  EXPECT_THAT(message("limits_csv = \"" CGDA_SHARED_DIR "/models/teo/joint_limits.csv\"\n"
                      "[[parts]]\nname = \"r\"\njoints = [\"r_shoulder_pitch\"]\n"),
              AllOf(HasSubstr("key 'limits_csv'"), HasSubstr("lies beyond the URDF's")));
  EXPECT_THAT(message("[[parts]]\nname = \"r\"\njoints = [\"r_nose_yaw\"]\n"),
              HasSubstr("joint 'r_nose_yaw' is not a movable joint of the URDF"));
  // Rounded outward by less than 1e-6 rad: the URDF's limit.
  const auto o = DdsRobotOptions::from_config(
      Config::parse(model + "[[parts]]\nname = \"r\"\njoints = [\"r_elbow_pitch\", \"r_wrist_yaw\"]\n"
                            "lower = [-0.174533, -1.570797]\nupper = [1.745330, 1.570797]\n"
                            "[[parts]]\nname = \"t\"\njoints = [\"waist_yaw\"]\n",
                    "robot.toml"),
      Preset::teo());
  ASSERT_EQ(o.parts.size(), 2u);
  EXPECT_DOUBLE_EQ(o.parts[1].lower[0], -1.0349802464);  // from the URDF
  EXPECT_DOUBLE_EQ(o.parts[1].upper[0], 0.8080874437);
}

// Options made in code are held to the ranges the config keys declare
// (DdsRobotOptions::visit), not only to "positive": a settle timeout of two hours
// is refused as it would be in a config, naming the key and the range.
TEST(DdsRobotOptions, OptionsMadeInCodeAreCheckedAgainstTheDeclaredRanges) {
  DdsRobotOptions o = in_code();
  EXPECT_NO_THROW(o.check());
  o.settle_timeout_s = 7200;
  try {
    o.check();
    ADD_FAILURE() << "a settle timeout of 7200 s was taken";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()),
                HasSubstr("dds_robot: key 'settle_timeout_s': expected a number 0.001 to 3600, found 7200"));
  }
  const auto keys = DdsRobot::describe().keys;
  const auto declared = std::find_if(keys.begin(), keys.end(), [](const KeySpec& k) { return k.name == "settle_timeout_s"; });
  ASSERT_NE(declared, keys.end());
  EXPECT_EQ(declared->default_value, "5");
  EXPECT_THAT(declared->doc, HasSubstr("0.001 to 3600"));
}

TEST(DdsRobotOptions, ConfigErrorsNameFileKeyAndValues) {
  auto message = [](const std::string& toml) {
    try {
      DdsRobotOptions::from_config(Config::parse(toml, "robot.toml"), Preset::teo());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("name = \"teo\"\n"), HasSubstr("parts"));
  EXPECT_THAT(message("[[parts]]\nname = \"rightArm\"\njoints = [\"a\", \"b\"]\nlower = [0.0]\nupper = [1.0]\n"),
              HasSubstr("expected 2 limits"));
  EXPECT_THAT(message("[[parts]]\nname = \"rightArm\"\njoints = [\"a\"]\n"), HasSubstr("limits_csv"));
  EXPECT_THAT(message("[[parts]]\nname = \"rightArm\"\njoints = [\"a\"]\nlower = [1.0]\nupper = [0.0]\n"),
              HasSubstr("lower <= upper"));
  EXPECT_THAT(message("[[parts]]\nname = \"right arm\"\njoints = [\"a\"]\nlower = [0.0]\nupper = [1.0]\n"),
              HasSubstr("'right arm'"));
  EXPECT_THAT(message("max_velocity = -1.0\n[[parts]]\nname = \"r\"\njoints = [\"a\"]\nlower = [0.0]\nupper = [1.0]\n"),
              HasSubstr("max_velocity"));
  EXPECT_THAT(message("limits_csv = \"" CGDA_SHARED_DIR "/models/teo/joint_limits.csv\"\n"
                      "[[parts]]\nname = \"r\"\njoints = [\"r_nose_yaw\"]\n"),
              HasSubstr("'r_nose_yaw' has no row"));
  const auto typo = Config::parse("max_velocty = 1.0\n[[parts]]\nname = \"r\"\njoints = [\"a\"]\nlower = [0.0]\nupper = [1.0]\n",
                                  "robot.toml");
  DdsRobotOptions::from_config(typo, Preset::teo());
  EXPECT_THROW(typo.check_all_used(), Error);
}

}  // namespace
}  // namespace cgda::dds_robot
