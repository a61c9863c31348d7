// A world description (configs/worlds/*.toml): the scene the simulator
// builds around the robot model. Every key is documented in
// configs/worlds/README.md; unknown keys are errors.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "virtual_camera.h"
#include "wall.h"

namespace cgda::sim {

enum class WorldKind { paint, iron };

// A frame fixed to a link of the robot: `xyz` [m] and `rpy` [rad] in the link frame.
struct LinkFrame {
  std::string link;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
};

// The iron world's board and iron (SPEC §6): the board top is a half-space
// (the board is larger than the arm's reach at that height) and the iron's
// sole a sphere; they meet through Simbody's compliant contact (Hertz with
// Hunt–Crossley dissipation).
struct IronScene {
  double board_top_z_m = 0;            // root frame
  Eigen::Vector3d sole_centre;          // sole sphere centre, tool link frame
  double sole_radius_m = 0.03;
  double stiffness_pa = 1e6;            // Simbody ContactMaterial stiffness
  double dissipation_s_per_m = 0.5;     // Hunt–Crossley dissipation
  double friction = 0.0;                // static = dynamic friction coefficient
  LinkFrame sensor;                     // the wrist force/torque sensor
  // What the sensor reads with nothing touching the iron (root-frame axes,
  // N): the weight of what hangs below it plus its bias, added to every
  // reading so that the simulated JR3 reads as the demonstrations' one did.
  Eigen::Vector3d sensor_force_offset = Eigen::Vector3d::Zero();
};

// Joint ranges every paint-wall cell must be reachable within (checked when
// the world is loaded): the joints the genes drive and the ranges the gene
// bounds map to (SPEC §5), the other joints at their initial values.
struct ReachCheck {
  std::vector<std::string> joints;
  std::vector<double> lower_deg, upper_deg;
  double step_deg = 2.0;
};

struct WorldDescription {
  std::filesystem::path file;
  WorldKind kind = WorldKind::paint;
  // Positions are reported in the demonstrations' root frame:
  // p_demo = p_model_root + root_offset (SPEC §1 data were recorded so).
  Eigen::Vector3d root_offset = Eigen::Vector3d::Zero();
  std::map<std::string, double> initial_deg;  // joints not named start at 0
  double max_step_deg = 2.0;                  // path sub-step (largest joint change)
  LinkFrame tool;                             // brush tip / iron TCP
  std::optional<WallGeometry> wall;           // paint
  std::optional<VirtualCamera> camera;        // paint
  std::optional<ReachCheck> reach;            // paint
  std::optional<IronScene> iron;              // iron

  // Loads and checks the file (every key read, check_all_used()).
  static WorldDescription load(const std::filesystem::path& file);
};

}  // namespace cgda::sim
