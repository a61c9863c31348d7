// Robot plugin "simulated": the "real" world as a simulator of its own, for a
// machine with no robot. It creates its simulator through cgda::PluginLoader
// from its `simulator` sub-table, so it never shares state with the mental
// simulator the host runs. Motor execution = Simulator::move, sensor
// perception = Simulator::sense (joints, wrench, rendered camera image).
//
// Config keys ([robot] table, besides `plugin`):
//   simulator      table: `plugin = "simbody"` and that plugin's keys
//   plugin_paths   optional list of folders searched first for the simulator
//                  plugin (relative to the config file), then the defaults
//   interventions  optional array of tables, scripted changes of the world
//                  by someone else (a person painting, moving the board,
//                  pushing the arm):
//       after_step = k      after the k-th motor execution (1-based), or
//       at_time_s = t       once t seconds of wall time have passed since the
//                           robot was made (checked before every motor
//                           execution and perception)
//       what = "paint_cells" | "move_board" | "push_joint" | ...
//       every other key is the intervention's parameters, handed to
//       Simulator::intervene(what, table). Each intervention is tried once on
//       a clone of the world when the robot is made, so a misspelt name or
//       key fails at start-up, not mid-run. Each one is logged on stderr
//       when it happens.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/intervention.h"
#include "cgda/robot.h"
#include "cgda/simulator.h"

namespace cgda::simulated {

class SimulatedRobot final : public Robot {
 public:
  explicit SimulatedRobot(const Config& config);
  static PluginDescription describe();  // its config keys
  // A robot around a simulator made elsewhere (tests).
  SimulatedRobot(std::shared_ptr<Simulator> world, std::vector<Intervention> interventions);

  const std::vector<std::string>& joint_names() const override { return world_->joint_names(); }
  void execute(std::span<const double> target, std::uint32_t move) override;
  // A simulated move is one Simulator::move, which has no motion in wall
  // time to cut short: an execute() in progress finishes its move; every
  // execute() after hold() throws, and the world stays where it is.
  void hold() noexcept override { held_.store(true); }
  SensorData perceive() override;
  // The world's sensors (its world estimates are the mind's, not perception's).
  SensorRequest provides() const override {
    SensorRequest r = world_->provides();
    r.world = false;
    return r;
  }

  int motor_executions() const { return steps_; }
  const Simulator& world() const { return *world_; }
  const std::vector<Intervention>& interventions() const { return interventions_; }

 private:
  void apply_due_by_time();
  void apply(Intervention& intervention, const std::string& when);

  std::shared_ptr<Simulator> world_;
  std::vector<Intervention> interventions_;
  std::chrono::steady_clock::time_point start_;
  int steps_ = 0;
  std::atomic<bool> held_{false};
};

}  // namespace cgda::simulated
