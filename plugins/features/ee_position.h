// Feature "ee_position" -> {"ee_x", "ee_y", "ee_z"}: the end-effector
// (tool frame) position [m] in the root frame of the demonstrations, from the
// perceived joint positions through the URDF model (forward kinematics of
// the same chain the simulator uses). `axes` keeps only some of them (a wipe
// along x at a height: ["x", "z"]), so that no column of mere noise enters
// the action model and its distances.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/feature.h"
#include "cgda/kinematics.h"

namespace cgda::features {

class EndEffectorPosition final : public Feature {
 public:
  // Keys: `model` (URDF path, required); `world` (a world toml: its tool frame
  // and root offset are used), and/or `link` + `xyz` (+ `rpy_deg`) +
  // `root_offset_xyz`, which override the world's. Without a world, `link`
  // is required. `axes` (default ["x", "y", "z"]) are the coordinates given,
  // in that order; `names` (one per axis, default ee_ and the axis) names the
  // columns, e.g. for a second point of the arm (elbow_x elbow_y elbow_z).
  explicit EndEffectorPosition(const Config& config);
  static PluginDescription describe();  // its config keys

  std::vector<std::string> names() const override { return names_; }
  // Joints are matched by name; a chain joint missing from the data is an error.
  void extract(const SensorData& sensors, std::span<double> out, WorldEstimate& world) const override;

 private:
  std::vector<std::string> names_;
  std::vector<int> axes_;  // 0, 1, 2 for x, y, z: of each column
  RobotModel model_;
  KinematicChain chain_;
  std::vector<int> chain_joints_;  // joint vector indices the chain uses
};

}  // namespace cgda::features
