// Moving a robot by hand over its command topics (cgda-jog, docs/cli.md):
// a joint, or the tool point along the root frame's axes, by small steps,
// so that a person can make a demonstration on the simulated arm
// (cgda-world) while cgda-record records it. Each step is a JointCommand
// (move 0: not a numbered move) from where the part is, or from where the
// last step sent it while the part follows it, to within its joints'
// limits. The mind of the world config (its [simulator]) turns a tool step
// into joint targets and refuses a step whose path takes a link into the
// world (Simulator::collision()).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgda/config.h"
#include "cgda/simulator.h"

namespace cgda::dds {

// The joint targets that move the tool point of `mind` (its features ee_x,
// ee_y, ee_z) by `delta` [m, root frame] from joints `q` (the mind's order),
// moving only the joints `movable` (indices into q): damped least squares
// on a numeric Jacobian, a few iterations, within the joints' limits. The
// mind is left synced to `q`. cgda::Error when the mind gives no tool
// position.
std::vector<double> tool_step(Simulator& mind, std::span<const double> q, std::span<const int> movable,
                              const Eigen::Vector3d& delta);

// The tool point of `mind` at joints q [m, root frame].
Eigen::Vector3d tool_point(Simulator& mind, std::span<const double> q);

class Jog {
 public:
  struct Options {
    std::optional<int> domain;  // else the config's [dds] domain, else CGDA_DOMAIN, else 0
    std::string part;           // empty: the [robot.parts] part with the most joints
    double max_velocity = 0.5;  // [rad/s] of each command
    std::string security_dir, identity;  // DDS Security, as the other tools take it
  };
  // `world`: the config cgda-world runs ([simulator], [robot], [dds]).
  Jog(const Config& world, const Options& options);
  ~Jog();
  Jog(const Jog&) = delete;
  Jog& operator=(const Jog&) = delete;

  const std::string& part() const;
  const std::vector<std::string>& joints() const;  // the part's, in its order
  std::vector<std::pair<double, double>> limits() const;  // of joints() [rad]
  std::string state_topic() const;
  std::string command_topic() const;
  int domain_id() const;

  // The part as last read: positions in joints() order, the controller it
  // follows and why it refuses commands (JointState), how old the reading is.
  struct State {
    std::vector<double> positions;
    std::string controller, refusing;
    double age_s = 0;
    std::uint64_t command_id = 0;
  };
  std::optional<State> state() const;
  // The tool point where the part is (the other parts where they were read).
  std::optional<Eigen::Vector3d> tool() const;

  // A step: the command it sent, or why none was sent (no state read yet,
  // a joint at its limit, a path into the world).
  struct Step {
    bool sent = false;
    std::string message;
    std::vector<double> target;  // joints() order
  };
  Step joint(std::size_t index, double delta_rad);
  Step tool(const Eigen::Vector3d& delta_m);
  Step hold();  // where the part is now
  // Waits until the part's state has its joints within 1e-3 rad of
  // `step`'s target, at most timeout_s; whether they got there.
  bool wait(const Step& step, double timeout_s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::dds
