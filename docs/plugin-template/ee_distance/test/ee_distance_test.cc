// Loads the plugin the way cgda-host does and checks it against the installed
// ee_position plugin (the tool's x y z): the distance to a point is the norm
// of the difference, at every pose.
#include <cmath>

#include <gtest/gtest.h>

#include <cgda/config.h>
#include <cgda/error.h>
#include <cgda/feature.h>
#include <cgda/plugin.h>

namespace {

const std::string kTool = "model = \"" TEO_URDF "\"\nlink = \"r_wrist_pitch_link\"\nxyz = [0.0, 0.0, -0.12]\n";

cgda::SensorData pose(double shoulder_pitch, double elbow_pitch) {
  cgda::SensorData s;
  s.joint_names = {"waist_yaw", "waist_pitch", "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                   "r_elbow_pitch", "r_wrist_yaw", "r_wrist_pitch"};
  s.joint_positions = {0.1, 0.0, shoulder_pitch, -0.5, 0.5, elbow_pitch, 0.8, 0.1};
  return s;
}

TEST(EeDistance, IsTheDistanceFromTheToolPositionToThePoint) {
  const cgda::PluginLoader loader({PLUGIN_DIR, REFERENCE_PLUGIN_DIR});
  auto distance_config = cgda::Config::parse(kTool + "point_xyz = [0.3, -0.4, 0.1]\n", "ee_distance.toml");
  auto distance = loader.create<cgda::Feature>("ee_distance", distance_config);
  distance_config.check_all_used();
  auto position = loader.create<cgda::Feature>("ee_position", cgda::Config::parse(kTool, "ee_position.toml"));
  ASSERT_EQ(distance->names(), std::vector<std::string>{"ee_distance"});
  int checked = 0;
  for (double a : {-0.4, 0.0, 0.3})
    for (double b : {0.0, 0.7, 1.4}) {
      cgda::WorldEstimate world;
      double d = NAN, p[3] = {NAN, NAN, NAN};
      distance->extract(pose(a, b), std::span<double>(&d, 1), world);
      position->extract(pose(a, b), std::span<double>(p, 3), world);
      EXPECT_NEAR(d, std::hypot(p[0] - 0.3, p[1] + 0.4, p[2] - 0.1), 1e-12) << a << " " << b;
      ++checked;
    }
  EXPECT_EQ(checked, 9);
}

TEST(EeDistance, AMissingJointIsAnError) {
  const cgda::PluginLoader loader({PLUGIN_DIR});
  auto distance = loader.create<cgda::Feature>("ee_distance", cgda::Config::parse(kTool + "point_xyz = [0, 0, 0]\n", "t"));
  cgda::SensorData s = pose(0, 0);
  s.joint_names.erase(s.joint_names.begin() + 5);  // r_elbow_pitch
  s.joint_positions.erase(s.joint_positions.begin() + 5);
  cgda::WorldEstimate world;
  double d = 0;
  try {
    distance->extract(s, std::span<double>(&d, 1), world);
    FAIL() << "no error";
  } catch (const cgda::Error& e) {
    EXPECT_NE(std::string(e.what()).find("r_elbow_pitch"), std::string::npos) << e.what();
  }
}

TEST(EeDistance, APointOfTwoNumbersNamesTheKey) {
  const cgda::PluginLoader loader({PLUGIN_DIR});
  try {
    loader.create<cgda::Feature>("ee_distance", cgda::Config::parse(kTool + "point_xyz = [0.3, 0.1]\n", "bad.toml"));
    FAIL() << "no error";
  } catch (const cgda::Error& e) {
    EXPECT_NE(std::string(e.what()).find("point_xyz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
  }
}

}  // namespace
