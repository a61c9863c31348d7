// The robot's part of a world file (configs/worlds/*.toml): the [robot]
// root offset and the [tool] frame, what forward kinematics needs to report
// tool positions as the simulator does. Read alone by the feature plugins
// (ee_position's `world` key), which must not depend on the world's objects;
// the simulator reads the rest of the file (world.h).
#pragma once

#include <filesystem>
#include <string>

#include <Eigen/Geometry>

#include "cgda/config.h"

namespace cgda::sim {

// A frame fixed to a link of the robot: `xyz` [m] and `rpy_deg` in the link frame.
struct LinkFrame {
  std::string link;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();

  // Table with `link` (required), `xyz` and `rpy_deg` (default zero).
  static LinkFrame from_config(const Config& table);
};

struct WorldRobot {
  // Positions are reported in the demonstrations' root frame:
  // p_demo = p_model_root + root_offset (docs/algorithms.md §1 data were recorded so).
  Eigen::Vector3d root_offset = Eigen::Vector3d::Zero();
  LinkFrame tool;  // brush tip / iron TCP: what ee_x, ee_y, ee_z report

  // Reads `robot.root_offset_xyz` and the [tool] table of `world` (a loaded
  // world file); the other keys are left to whoever checks the whole file.
  static WorldRobot from_config(const Config& world);
  static WorldRobot load(const std::filesystem::path& world_file) { return from_config(Config::load(world_file)); }
};

}  // namespace cgda::sim
