// Kinematics of the configured robot, part of the SDK (libcgda): the URDF
// read with urdfdom, its movable joints (name, limits) and the serial chain
// from the root link to any link as fixed joint-origin transforms and joint
// axes; forward kinematics of link poses and of a tool point. The simbody
// simulator's hot path and the feature plugins (ee_position, and any
// out-of-tree one) evaluate the same chain, so the mind and perception see
// one model.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace urdf {
class ModelInterface;
}

namespace cgda {

// One joint of the URDF as the simulator uses it.
struct ModelJoint {
  std::string name;
  std::string parent_link;
  std::string child_link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link -> joint frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit, joint frame
  bool movable = false;                                      // revolute or continuous (fixed otherwise)
  bool continuous = false;                                   // turns freely: its limits are one turn each way
  double lower = 0, upper = 0;                               // [rad]
  int index = -1;                                            // into the joint vector, -1 if fixed
};

// A link's <visual> shape: what a viewer draws (cgda-view); the simulator
// never reads it. Meshes are not taken (a link with only meshes is drawn
// from the chain, as one without <visual>).
struct ModelVisual {
  enum class Shape { box, cylinder, sphere };
  Shape shape = Shape::box;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // link frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();            // box: edge lengths [m]
  double radius = 0, length = 0;                             // cylinder (along z), sphere [m]
  std::array<double, 3> rgb{0.66, 0.72, 0.79};               // its <material> <color>, when given
};

struct ModelLink {
  std::string name;
  std::vector<ModelVisual> visuals;
  // Its <collision> shapes (the same kinds; rgb unused): what the mind keeps
  // out of the world's objects. A link with none is kept out as a capsule
  // along the chain (docs/urdf.md). collision_meshes: it had <mesh> ones,
  // which are not taken.
  std::vector<ModelVisual> collisions;
  bool collision_meshes = false;
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();             // link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         // about the COM, link axes
  int parent_joint = -1;                                     // into joints(), -1 for the root
};

// A serial chain: root link -> ... -> `tip` link, then a fixed tool offset.
class KinematicChain {
 public:
  struct Step {
    Eigen::Isometry3d origin;
    Eigen::Vector3d axis;
    int index;  // joint vector index, -1 for a fixed joint
  };

  KinematicChain() = default;
  KinematicChain(std::vector<Step> steps, Eigen::Isometry3d base, Eigen::Isometry3d tool);

  // Pose of the tool frame in the base (demonstration root) frame.
  Eigen::Isometry3d pose(std::span<const double> q) const;
  Eigen::Vector3d position(std::span<const double> q) const { return pose(q).translation(); }

  // Fast evaluation along a straight joint-space path q(s) = from + s (to - from):
  // the transforms before the first and after the last joint that moves are
  // computed once, so each sample costs only the moving part of the chain.
  class Sweep {
   public:
    Eigen::Vector3d position(double s) const;

   private:
    friend class KinematicChain;
    Eigen::Isometry3d before_;  // base -> frame of the first moving joint (its origin included)
    struct Moving {
      Eigen::Vector3d axis;
      double from, delta;
      Eigen::Isometry3d after;  // this joint's rotation -> next moving joint's frame
    };
    std::vector<Moving> moving_;
    Eigen::Vector3d tip_;       // tool point in the last moving joint's rotated frame
    bool fixed_ = true;
    Eigen::Vector3d fixed_tip_;
  };
  Sweep sweep(std::span<const double> from, std::span<const double> to) const;

  const std::vector<Step>& steps() const { return steps_; }
  const Eigen::Isometry3d& base() const { return base_; }
  const Eigen::Isometry3d& tool() const { return tool_; }

 private:
  std::vector<Step> steps_;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tool_ = Eigen::Isometry3d::Identity();
};

class RobotModel {
 public:
  // Parses the URDF. Errors (cgda::Error) name the file: unreadable, not a
  // URDF, a joint type the simulator does not handle (only revolute and fixed).
  static RobotModel load(const std::filesystem::path& urdf_file);

  const std::filesystem::path& file() const { return file_; }
  const std::string& root_link() const { return root_; }
  // Movable joints, in depth-first order from the root (the joint vector order).
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  std::vector<std::pair<double, double>> joint_limits() const;
  const std::vector<ModelJoint>& joints() const { return joints_; }  // every joint, parents first
  const std::vector<ModelLink>& links() const { return links_; }     // root first, parents first

  // Index in the joint vector; unknown name -> cgda::Error listing the joints.
  // `what` says who asked (e.g. "worlds/paint.toml:12:3: key 'robot.hold_deg'").
  int joint_index(const std::string& name, const std::string& what) const;
  int link_index(const std::string& name, const std::string& what) const;

  // Chain from the root link to `link`, then `tool` (a pose in `link`'s frame);
  // `base` places the root link in the frame positions are reported in.
  KinematicChain chain(const std::string& link, const Eigen::Isometry3d& tool,
                       const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) const;

 private:
  std::filesystem::path file_;
  std::string root_;
  std::vector<std::string> joint_names_;
  std::vector<ModelJoint> joints_;
  std::vector<ModelLink> links_;
};

// Rotation from roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw);

}  // namespace cgda
