// The Simbody multibody system of the robot and, for the iron world, the
// board and the iron's compliant contact. Simbody 3.7's headers do not
// compile as C++20 (ambiguous reversed operator== on its index types), so
// this file and multibody.cc are C++17 and expose only plain types: the
// rest of the plugin never includes Simbody.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace cgda::sim {

// One link of the tree and the joint that carries it (none for the root).
struct MultibodyLink {
  std::string name;
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM
  int parent = -1;                                    // link index, -1 for the root
  bool movable = false;                               // revolute (weld otherwise)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0;
  int joint_index = -1;
};

struct ContactSetup {
  int tool_link = -1;               // link carrying the iron
  Eigen::Vector3d sole_centre = Eigen::Vector3d::Zero();
  double sole_radius = 0.03;
  double stiffness = 1e6, dissipation = 0.5, friction = 0;
  double board_top_z = 0;           // in the root frame of the demonstrations (Ground)
  int sensor_link = -1;
  Eigen::Isometry3d sensor_offset = Eigen::Isometry3d::Identity();
};

class Multibody {
 public:
  // Links parents first; root_offset places the root link in Ground.
  Multibody(const std::vector<MultibodyLink>& links, const Eigen::Vector3d& root_offset,
            const std::optional<ContactSetup>& contact);
  ~Multibody();
  Multibody(const Multibody&) = delete;
  Multibody& operator=(const Multibody&) = delete;

  // A SimTK::State of this system (copyable, one per simulator instance).
  class State {
   public:
    State();
    ~State();
    State(const State&);
    State& operator=(const State&);

   private:
    friend class Multibody;
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };
  State default_state() const;

  // Sets joint angles (joint vector order) and the board's offset, zero speeds,
  // and realizes the state through Velocity (contact forces available).
  void realize(State& state, const std::vector<double>& q, double board_offset) const;
  // Of a realized state: pose of a link's frame in Ground.
  Eigen::Isometry3d link_pose(const State& state, int link) const;
  // Of a realized state: the wrench the hand applies to the iron (force, then
  // moment about the sensor origin; Ground axes) = minus the contact wrench.
  std::array<double, 6> hand_wrench_on_tool(const State& state) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::sim
