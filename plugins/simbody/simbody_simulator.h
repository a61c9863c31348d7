// The "simbody" simulator plugin: TEO's mental model of itself and of the
// paint or iron world (SPEC §4, §6). The robot is a Simbody multibody
// system built from the URDF (a Pin mobilizer per revolute joint, a linear
// stop at each joint's limits); the iron world adds the board and the iron
// as compliant contact surfaces whose force Simbody computes. The arm is
// position controlled: a move follows the straight joint-space path to the
// (clamped) target, and the world changes along the whole path.
//
// The hot path of mental execution never realizes Simbody for the arm: the
// tool's path comes from the URDF chain (the same model, checked against
// Simbody in the tests), and only the iron's contact force realizes the
// Simbody state, once per evaluation.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "cgda/simulator.h"
#include "cgda/kinematics.h"
#include "wall.h"
#include "world.h"

namespace cgda::sim {

class SimbodySimulator final : public Simulator {
 public:
  // Config keys: `model` (URDF path), `world` (world toml path), optional
  // `check_reach` (bool, default true: every wall cell must be reachable).
  explicit SimbodySimulator(const Config& config);
  static PluginDescription describe();  // its config keys
  SimbodySimulator(const std::filesystem::path& model, const std::filesystem::path& world, bool check_reach = true);
  ~SimbodySimulator() override;
  SimbodySimulator(const SimbodySimulator&);
  SimbodySimulator& operator=(const SimbodySimulator&) = delete;

  const std::vector<std::string>& joint_names() const override;
  std::vector<std::pair<double, double>> joint_limits() const override;
  void reset() override;
  void sync(const SensorData& perceived) override;
  void move(std::span<const double> target) override;
  std::vector<double> joint_positions() const override { return q_; }
  std::vector<std::string> feature_names() const override;
  void features(std::span<double> out) const override;
  void sense(const SensorRequest& request, SensorData& out) const override;
  SensorRequest provides() const override;
  void intervene(const std::string& what, const Config& params) override;
  std::unique_ptr<Simulator> clone() const override;
  bool copy_state_from(const Simulator& other) override;  // another SimbodySimulator of the same model and world

  // Beyond the interface, for tests and tools.
  const RobotModel& model() const;
  const WorldDescription& world() const;
  const PaintedCells& painted_cells() const { return cells_; }
  Eigen::Vector3d tool_position() const;           // from the URDF chain (root frame of the demos)
  Eigen::Vector3d simbody_tool_position() const;   // the same point from the realized Simbody state
  Wrench wrench() const;                           // iron: what the wrist sensor reads
  double board_offset_m() const { return board_dz_; }

 private:
  struct Shared;
  void check_reach() const;
  void realize_contact() const;

  std::shared_ptr<const Shared> shared_;
  std::vector<double> q_;
  PaintedCells cells_;
  double board_dz_ = 0;
  struct SimbodyState;
  std::unique_ptr<SimbodyState> simbody_;  // per instance: SimTK::State + wrench cache
};

}  // namespace cgda::sim
