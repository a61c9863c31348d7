// A toy world for testing strategies without Simbody: a planar two-joint arm
// (links of length 1, joints "q0" and "q1") in front of a one-dimensional
// wall of `cells` cells spread over q0 in [wall_lower_deg, wall_upper_deg].
// The brush is down while q1 >= brush_deg; a move follows the straight
// joint-space path from the current joints to the target and paints every
// cell the brush sweeps while down, so "painted" depends on the path (like
// the paint action), while "x" and "y" (the end effector) depend on the pose
// only. Deterministic; clone() copies the whole state.
//
// Config keys: cells (10), wall_lower_deg (0), wall_upper_deg (90),
// brush_deg (45), initial_deg ([0, 0]).
// Interventions: "paint_cells" {cells = [indices]}, "push_joint"
// {joint = "q0", delta_deg}, "move_board" {offset_deg} (shifts the wall and
// its paint along q0).
// sense() always reports the world as "painted_cells" (0/1 per cell) and
// "wall_offset_deg", which sync() reads back.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cgda/config.h"
#include "cgda/simulator.h"

namespace cgda::toy {

class ToySimulator final : public Simulator {
 public:
  explicit ToySimulator(const Config& config);
  static PluginDescription describe();

  const std::vector<std::string>& joint_names() const override { return joint_names_; }
  std::vector<std::pair<double, double>> joint_limits() const override;
  void reset() override;
  void sync(const SensorData& perceived) override;
  void move(std::span<const double> target) override;
  std::vector<double> joint_positions() const override { return joints_; }
  std::vector<std::string> feature_names() const override { return {"x", "y", "painted"}; }
  void features(std::span<double> out) const override;
  void sense(const SensorRequest& request, SensorData& out) const override;
  SensorRequest provides() const override { return {false, false, true}; }
  void intervene(const std::string& what, const Config& params) override;
  std::unique_ptr<Simulator> clone() const override { return std::make_unique<ToySimulator>(*this); }

  const std::vector<double>& painted_cells() const { return painted_; }
  int moves() const { return moves_; }  // moves since construction or reset

 private:
  void paint_sweep(double q0_from, double q0_to);  // [rad]

  std::vector<std::string> joint_names_{"q0", "q1"};
  int cells_ = 10;
  double wall_lower_deg_ = 0, wall_upper_deg_ = 90, brush_deg_ = 45;
  std::vector<double> initial_;   // [rad]
  std::vector<double> joints_;    // [rad]
  std::vector<double> painted_;   // 0/1 per cell
  double offset_deg_ = 0;         // the wall's shift along q0
  double time_s_ = 0;             // 1 rad/s along the path
  int moves_ = 0;
};

}  // namespace cgda::toy
