// The Simbody multibody system of the robot and the contact shapes of the
// world's objects (a board, a box, an iron's sole), which meet through
// Simbody's compliant contact. Simbody 3.7's headers do not
// compile as C++20 (ambiguous reversed operator== on its index types), so
// this file and multibody.cc are C++17 and expose only plain types: the
// rest of the plugin never includes Simbody.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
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

// A contact shape in its body's frame (a link's, or a world body's). A
// half-space is the solid below the frame's xy plane (+z outward). Spheres
// meet half-spaces and spheres through Simbody's compliant contact (Hertz,
// Hunt–Crossley); a box meets spheres only, through this file's own
// penalty force of the same law (multibody.cc says why), and exerts no
// force on a half-space or another box (the simulator refuses worlds where
// those could meet).
struct MultibodySurface {
  enum class Shape { half_space, box, sphere };
  Shape shape = Shape::half_space;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double radius = 0;
  double stiffness = 1e6, dissipation = 0.5, friction = 0;
};

struct MultibodyContact {
  // Shapes fixed to a robot link: (link index, shape in the link frame).
  std::vector<std::pair<int, MultibodySurface>> on_links;
  // Bodies fixed to the world, each moved as a whole by a translation along
  // Ground's axes (realize()'s displacements, in this order).
  struct Body {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in Ground
    std::vector<MultibodySurface> surfaces;
  };
  std::vector<Body> bodies;
  // The wrist force/torque sensor (-1: none): it reads what touches the
  // shapes on its link and on the links it carries.
  int sensor_link = -1;
  Eigen::Isometry3d sensor_offset = Eigen::Isometry3d::Identity();
};

class Multibody {
 public:
  // Links parents first; root_offset places the root link in Ground.
  Multibody(const std::vector<MultibodyLink>& links, const Eigen::Vector3d& root_offset,
            const MultibodyContact& contact);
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

  // Sets joint angles (joint vector order) and the world bodies'
  // displacements, zero speeds, and realizes the state through Velocity
  // (contact forces available).
  void realize(State& state, const std::vector<double>& q, const std::vector<Eigen::Vector3d>& displacements) const;
  // Of a realized state: pose of a link's frame in Ground.
  Eigen::Isometry3d link_pose(const State& state, int link) const;
  // Of a realized state: the wrench the hand applies to what it carries
  // against the contacts (force, then moment about the sensor origin;
  // Ground axes) = minus the contact wrench on the sensed shapes. Zero
  // without a sensor.
  std::array<double, 6> sensor_wrench(const State& state) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::sim
