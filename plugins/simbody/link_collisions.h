// The robot's links against the world's solids, in the mind (docs/algorithms.md
// §6): a move whose straight joint-space path takes a link into an object
// is infeasible, so that a plan never sends the arm through the world.
//
// Each link is a set of capsules: its URDF <collision> shapes (a sphere, a
// cylinder or a box each bounded by one capsule), or, for a link without
// any (TEO's model has none), a capsule along the chain from its parent's
// joint to its own; the objects fixed to a link are its capsules too. The
// tool is its link, what comes after it and what they carry, and a capsule
// from its link to the tool point. It may touch the objects it works on
// (their `tool_contact`: the wall it paints, the board it presses, through
// the physics' compliant contact), and nothing else is allowed to touch
// anything. A path is checked by conservative advancement: at a point of
// the path, every capsule's clearance from every solid is bounded from
// below, and no point of a capsule moves faster than the sum over the
// joints before it of the joint's speed times its lever arm, so the path
// advances by the smallest clearance over that speed, and a capsule that
// stays clear of everything costs one pose of the chain at each end.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/kinematics.h"
#include "cgda/world_object.h"

namespace cgda::sim {

// A solid of the world (WorldObject::solids()) in the robot's root frame,
// before its object's displacement.
struct Solid {
  std::size_t object = 0;  // the simulator's object index
  bool tool_contact = false;  // the tool may touch it
  ContactSurface::Shape shape = ContactSurface::Shape::box;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // root <- the shape's frame
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double radius = 0;
};

// A capsule of a link: the segment a-b in the frame of link `frame` (a
// link index of the model), swollen by `radius`.
struct LinkCapsule {
  std::string link;  // the link it stands for ("tool" for the tool's own, an object's name for what a link carries)
  int frame = 0;
  bool tool = false;  // part of the tool
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0;
};

// A capsule that holds the box of `half` extents at `pose` (its frame):
// along its longest edge, swollen to the half-diagonal of the other two.
void bound_box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half, LinkCapsule& out);

// Where a path first met a solid.
struct LinkHit {
  int capsule = -1, solid = -1;
  double depth_m = 0;  // how far the capsule is inside the solid there (at least 0)
  double s = 0;        // along the path, 0 at its start and 1 at its end
  explicit operator bool() const { return capsule >= 0; }
};

class LinkCollisions {
 public:
  // Each clone's buffers: the chain's poses, and the clearances at the
  // start of the last path checked (the candidates of one step all start
  // from the same state).
  struct Scratch {
    std::vector<Eigen::Isometry3d> poses, start_poses, fixed;
    std::vector<char> moved, turns;  // per link, per joint
    std::vector<double> clearance;
    std::vector<double> speed;
    std::vector<double> cached_from;
    std::vector<double> cached_clearance;
    std::vector<Eigen::Vector3d> cached_shift;
    bool cached = false;
  };

  LinkCollisions() = default;
  // `tool_link`, `tool_point` (in its frame): the tool; `carried`: the
  // capsules of what the links carry (`tool` is set here); `link_radius`:
  // the radius of a capsule along the chain [m].
  LinkCollisions(const RobotModel& model, const Eigen::Vector3d& root_offset, int tool_link,
                 const Eigen::Vector3d& tool_point, std::vector<LinkCapsule> carried, std::vector<Solid> solids,
                 double link_radius);

  bool empty() const { return capsules_.empty() || solids_.empty(); }
  const std::vector<LinkCapsule>& capsules() const { return capsules_; }
  const std::vector<Solid>& solids() const { return solids_; }

  // The first contact along the straight path from -> to, the solids
  // shifted by their objects' displacements (one per object), or none.
  // Each step moves no capsule farther than its clearance, or than kGraze
  // when a capsule passes closer than that: a capsule may graze a solid by
  // up to kGraze between two checks, never more.
  static constexpr double kGraze = 1e-3;  // [m]
  LinkHit path(std::span<const double> from, std::span<const double> to, std::span<const Eigen::Vector3d> shift,
               Scratch& scratch) const;
  // The contact at joints q, or none.
  LinkHit at(std::span<const double> q, std::span<const Eigen::Vector3d> shift, Scratch& scratch) const;

 private:
  struct Joint {
    int parent = 0, child = 0;  // link indices
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    int index = -1;             // joint vector index, -1 if fixed
  };
  void poses(std::span<const double> from, std::span<const double> to, double s,
             std::vector<Eigen::Isometry3d>& out) const;
  // Every capsule's clearance (a lower bound; <= 0: in contact) into
  // `out`, and the worst contact into `hit` when there is one; only those
  // on a link `moved` marks, when given (the others keep theirs).
  void clearances(const std::vector<Eigen::Isometry3d>& poses, std::span<const Eigen::Vector3d> shift,
                  std::vector<double>& out, LinkHit& hit, const std::vector<char>* moved = nullptr) const;

  std::vector<Joint> joints_;  // parents first, only those before a capsule
  std::size_t links_ = 0;
  Eigen::Isometry3d root_ = Eigen::Isometry3d::Identity();
  std::vector<LinkCapsule> capsules_;
  // Per capsule: the movable joints before it, each with a bound of the
  // distance from the joint to any point of the capsule [m].
  std::vector<std::vector<std::pair<int, double>>> levers_;
  std::vector<Solid> solids_;
  std::vector<Eigen::Isometry3d> to_solid_;  // each solid's pose, inverted
};

// Distances, exposed for the tests: from the segment a-b to a solid's
// surface (negative inside a half-space; 0 where the segment meets a box
// or a sphere), the solid's pose in the segment's frame.
double segment_distance(const Solid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace cgda::sim
