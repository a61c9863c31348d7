// A world description (configs/worlds/*.toml): the scene the simulator
// builds around the robot model, as a list of objects whose types are
// plugins (cgda/world_object.h) plus the world-level parts that are not
// objects: the robot's start, the tool, and the sensors (a camera, a wrist
// force/torque sensor), each optional. Every key is documented in
// configs/worlds/README.md; unknown keys are errors.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "cgda/world_object.h"
#include "virtual_camera.h"
#include "world_robot.h"

namespace cgda::sim {

// One [[objects]] table: the plugin that gives the type, where it stands,
// and the object the plugin made from the table.
struct WorldObjectEntry {
  std::string type;  // plugin name
  std::string name;  // unique in the world (default: the type, numbered when repeated)
  // Fixed to the world (link empty; pose in the root frame) or to a robot
  // link (pose in that link's frame).
  std::string link;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // The tool works on it and may touch it (the wall it paints, the board
  // it presses); the robot's links and anything else may not.
  bool tool_contact = false;
  std::string where;  // "FILE:LINE:COL: key 'objects[k]'" for messages
  std::shared_ptr<const WorldObject> object;
};

// The wrist force/torque sensor: its frame (moments are about its origin)
// and what it reads with nothing touching (root-frame axes, N): the weight
// of what hangs below it plus its bias, added to every reading so that the
// simulated JR3 reads as the demonstrations' one did.
struct ForceSensor {
  LinkFrame frame;
  Eigen::Vector3d force_offset = Eigen::Vector3d::Zero();
};

// Joint ranges the tool must reach every part of the objects that follow it
// within (checked when the world is loaded): the joints the genes drive and
// the ranges the gene bounds map to (docs/algorithms.md §5), the other joints at their
// initial values.
struct ReachCheck {
  std::vector<std::string> joints;
  std::vector<double> lower_deg, upper_deg;
  double step_deg = 2.0;
};

struct WorldDescription {
  std::filesystem::path file;
  WorldRobot robot;                           // root offset, tool frame
  std::map<std::string, double> initial_deg;  // joints not named start at 0
  double max_step_deg = 2.0;                  // path sub-step (largest joint change)
  std::optional<VirtualCamera> camera;
  std::optional<ForceSensor> sensor;
  std::optional<ReachCheck> reach;
  std::vector<WorldObjectEntry> objects;

  // Loads and checks the file (every key read, check_all_used()), loading
  // each object's type with cgda::PluginLoader: the file's [plugins] paths
  // (relative to it), then CGDA_PLUGIN_PATH, the build tree, the install
  // prefix.
  static WorldDescription load(const std::filesystem::path& file);
};

}  // namespace cgda::sim
