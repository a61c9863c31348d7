#include "link_collisions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cgda/error.h"

namespace cgda::sim {
namespace {

// Joints closer than this to their parent's frame make no capsule (TEO's
// wrist joints share one origin): the same rule as the drawn links.
constexpr double kShortestLink = 1e-3;  // [m]

double point_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double point_box(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
}

// The distance from a segment to an axis-aligned box about the origin: the
// distance from a point moving on the segment to a convex set is convex in
// the segment's parameter, so a golden-section search finds its minimum.
double segment_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& half) {
  const auto f = [&](double t) { return point_box(a + t * (b - a), half); };
  constexpr double kGolden = 0.6180339887498949;
  double lo = 0, hi = 1;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  // 40 steps shrink the interval to 0.618^40 ~ 4e-9 of the segment.
  for (int k = 0; k < 40 && f1 + f2 > 0; ++k) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - kGolden * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + kGolden * (hi - lo), f2 = f(x2);
    }
  }
  return std::min({f(0), f(1), f1, f2});
}

}  // namespace

namespace {

double distance_in(const Solid& solid, const Eigen::Isometry3d& to_solid, const Eigen::Vector3d& a_root,
                   const Eigen::Vector3d& b_root) {
  const Eigen::Vector3d a = to_solid * a_root, b = to_solid * b_root;
  switch (solid.shape) {
    case ContactSurface::Shape::half_space: return std::min(a.z(), b.z());
    case ContactSurface::Shape::sphere: return std::max(0.0, point_segment(Eigen::Vector3d::Zero(), a, b) - solid.radius);
    case ContactSurface::Shape::box: break;
  }
  return segment_box(a, b, solid.half_extents);
}

}  // namespace

void bound_box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half, LinkCapsule& out) {
  Eigen::Index longest = 0;
  half.maxCoeff(&longest);
  const Eigen::Vector3d along = pose.linear().col(longest) * half[longest];
  out.a = pose.translation() - along, out.b = pose.translation() + along;
  out.radius = std::sqrt(std::max(0.0, half.squaredNorm() - half[longest] * half[longest]));  // >= 0 in exact arithmetic
}

double segment_distance(const Solid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return distance_in(solid, solid.pose.inverse(), a, b);
}

LinkCollisions::LinkCollisions(const RobotModel& model, const Eigen::Vector3d& root_offset, int tool_link,
                               const Eigen::Vector3d& tool_point, std::vector<LinkCapsule> carried,
                               std::vector<Solid> solids, double link_radius)
    : links_(model.links().size()), root_(Eigen::Translation3d(root_offset)), solids_(std::move(solids)) {
  for (const Solid& solid : solids_) to_solid_.push_back(solid.pose.inverse());
  const auto& links = model.links();
  const auto& joints = model.joints();
  // The tool's subtree: its link and every link after it.
  std::vector<bool> tool(links.size(), false);
  tool[static_cast<std::size_t>(tool_link)] = true;
  for (const ModelJoint& j : joints)  // parents first
    if (tool[static_cast<std::size_t>(model.link_index(j.parent_link, "collisions"))])
      tool[static_cast<std::size_t>(model.link_index(j.child_link, "collisions"))] = true;

  for (std::size_t k = 0; k < links.size(); ++k) {
    const ModelLink& l = links[k];
    if (!l.collisions.empty()) {
      for (const ModelVisual& c : l.collisions) {
        LinkCapsule cap;
        cap.link = l.name;
        cap.frame = static_cast<int>(k);
        cap.tool = tool[k];
        const Eigen::Vector3d centre = c.origin.translation();
        switch (c.shape) {
          case ModelVisual::Shape::sphere: cap.a = cap.b = centre, cap.radius = c.radius; break;
          case ModelVisual::Shape::cylinder: {
            const Eigen::Vector3d half = c.origin.linear().col(2) * (c.length / 2);
            cap.a = centre - half, cap.b = centre + half, cap.radius = c.radius;
            break;
          }
          case ModelVisual::Shape::box: bound_box(c.origin, c.size / 2, cap); break;
        }
        capsules_.push_back(cap);
      }
      continue;
    }
    // A capsule along the chain, from the parent's joint to this link's,
    // rigid in the parent's frame (the parent's, when it has its own shapes).
    if (l.parent_joint < 0) continue;
    const ModelJoint& j = joints[static_cast<std::size_t>(l.parent_joint)];
    const int parent = model.link_index(j.parent_link, "collisions");
    if (!links[static_cast<std::size_t>(parent)].collisions.empty()) continue;
    if (j.origin.translation().norm() < kShortestLink) continue;
    capsules_.push_back(
        {l.name, parent, tool[static_cast<std::size_t>(parent)], Eigen::Vector3d::Zero(), j.origin.translation(), link_radius});
  }
  if (tool_point.norm() >= kShortestLink)
    capsules_.push_back({"tool", tool_link, true, Eigen::Vector3d::Zero(), tool_point, link_radius * 0.6});
  for (LinkCapsule& c : carried) {
    c.tool = tool[static_cast<std::size_t>(c.frame)];
    capsules_.push_back(std::move(c));
  }

  // The joints before some capsule, and each capsule's levers.
  std::vector<bool> needed(links.size(), false);
  for (const LinkCapsule& c : capsules_) needed[static_cast<std::size_t>(c.frame)] = true;
  for (auto it = joints.rbegin(); it != joints.rend(); ++it)  // children first
    if (needed[static_cast<std::size_t>(model.link_index(it->child_link, "collisions"))])
      needed[static_cast<std::size_t>(model.link_index(it->parent_link, "collisions"))] = true;
  for (const ModelJoint& j : joints) {
    const int child = model.link_index(j.child_link, "collisions");
    if (!needed[static_cast<std::size_t>(child)]) continue;
    joints_.push_back({model.link_index(j.parent_link, "collisions"), child, j.origin, j.axis, j.movable ? j.index : -1});
  }
  for (const LinkCapsule& c : capsules_) {
    // From the capsule's frame back to the root: a joint's lever is the
    // length of the chain from it to the frame, plus the farthest end.
    std::vector<std::pair<int, double>> levers;
    double reach = std::max(c.a.norm(), c.b.norm());
    int link = c.frame;
    while (links[static_cast<std::size_t>(link)].parent_joint >= 0) {
      const ModelJoint& j = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(link)].parent_joint)];
      if (j.movable) levers.emplace_back(j.index, reach);
      reach += j.origin.translation().norm();
      link = model.link_index(j.parent_link, "collisions");
    }
    levers_.push_back(std::move(levers));
  }
}

void LinkCollisions::poses(std::span<const double> from, std::span<const double> to, double s,
                           std::vector<Eigen::Isometry3d>& out) const {
  out.resize(links_);
  out[0] = root_;
  for (const Joint& j : joints_) {
    Eigen::Isometry3d p = out[static_cast<std::size_t>(j.parent)] * j.origin;
    if (j.index >= 0) {
      const auto i = static_cast<std::size_t>(j.index);
      p.rotate(Eigen::AngleAxisd(from[i] + s * (to[i] - from[i]), j.axis));
    }
    out[static_cast<std::size_t>(j.child)] = p;
  }
}

void LinkCollisions::clearances(const std::vector<Eigen::Isometry3d>& poses, std::span<const Eigen::Vector3d> shift,
                                std::vector<double>& out, LinkHit& hit, const std::vector<char>* moved) const {
  out.resize(capsules_.size());
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    const LinkCapsule& cap = capsules_[c];
    if (moved != nullptr && !(*moved)[static_cast<std::size_t>(cap.frame)]) continue;  // its clearance stands
    const Eigen::Isometry3d& frame = poses[static_cast<std::size_t>(cap.frame)];
    const Eigen::Vector3d a = frame * cap.a, b = frame * cap.b;
    const Eigen::Vector3d mid = (a + b) / 2;
    const double half = (b - a).norm() / 2;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < solids_.size(); ++k) {
      const Solid& solid = solids_[k];
      if (cap.tool && solid.tool_contact) continue;
      const Eigen::Vector3d d = shift[solid.object];
      double g;
      if (solid.shape == ContactSurface::Shape::box) {
        // A lower bound first: the segment lies within `half` of its middle.
        const double bound = point_box(to_solid_[k] * (mid - d), solid.half_extents) - half - cap.radius;
        g = bound > 0 ? bound : distance_in(solid, to_solid_[k], a - d, b - d) - cap.radius;
      } else {
        g = distance_in(solid, to_solid_[k], a - d, b - d) - cap.radius;
      }
      least = std::min(least, g);
      if (g <= 0 && (!hit || -g > hit.depth_m)) hit = {static_cast<int>(c), static_cast<int>(k), -g, 0};
    }
    out[c] = least;
  }
}

LinkHit LinkCollisions::at(std::span<const double> q, std::span<const Eigen::Vector3d> shift, Scratch& scratch) const {
  LinkHit hit;
  if (empty()) return hit;
  poses(q, q, 0, scratch.poses);
  clearances(scratch.poses, shift, scratch.clearance, hit);
  return hit;
}

LinkHit LinkCollisions::path(std::span<const double> from, std::span<const double> to,
                             std::span<const Eigen::Vector3d> shift, Scratch& scratch) const {
  LinkHit hit;
  if (empty()) return hit;
  // The start: as cached when the last path started here too (the
  // candidates of one step all do).
  const bool same_start = scratch.cached && std::equal(from.begin(), from.end(), scratch.cached_from.begin(),
                                                       scratch.cached_from.end()) &&
                          std::equal(shift.begin(), shift.end(), scratch.cached_shift.begin(), scratch.cached_shift.end());
  if (!same_start) {
    poses(from, from, 0, scratch.start_poses);
    clearances(scratch.start_poses, shift, scratch.cached_clearance, hit);
    scratch.cached_from.assign(from.begin(), from.end());
    scratch.cached_shift.assign(shift.begin(), shift.end());
    scratch.cached = true;
  } else {
    for (std::size_t c = 0; c < capsules_.size(); ++c)
      if (scratch.cached_clearance[c] <= 0) return at(from, shift, scratch);
  }
  if (hit) return hit;
  scratch.clearance = scratch.cached_clearance;

  // What moves along this path: the links after a joint whose angle
  // changes. The others keep their start poses, and a joint that keeps its
  // angle after one that moves is one fixed transform.
  const std::size_t n = joints_.size();
  scratch.moved.assign(links_, 0);
  scratch.fixed.resize(n);
  scratch.turns.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const Joint& j = joints_[k];
    const bool turns = j.index >= 0 && to[static_cast<std::size_t>(j.index)] != from[static_cast<std::size_t>(j.index)];
    scratch.turns[k] = turns;
    scratch.moved[static_cast<std::size_t>(j.child)] = turns || scratch.moved[static_cast<std::size_t>(j.parent)];
    if (!turns) {
      scratch.fixed[k] = j.origin;
      if (j.index >= 0) scratch.fixed[k].rotate(Eigen::AngleAxisd(from[static_cast<std::size_t>(j.index)], j.axis));
    }
  }
  // Each capsule's speed: a bound of any of its points' motion per unit of s [m].
  std::vector<double>& speed = scratch.speed;
  speed.assign(capsules_.size(), 0.0);
  double fastest = 0;
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    for (const auto& [joint, lever] : levers_[c])
      speed[c] += std::abs(to[static_cast<std::size_t>(joint)] - from[static_cast<std::size_t>(joint)]) * lever;
    fastest = std::max(fastest, speed[c]);
  }
  if (fastest == 0) return hit;  // nothing moves: the start was clear
  scratch.poses = scratch.start_poses;
  double s = 0;
  while (s < 1) {
    // The largest step no capsule can cross its clearance in, and at least
    // one in which none moves farther than kGraze.
    double step = 1;
    for (std::size_t c = 0; c < capsules_.size(); ++c)
      if (speed[c] > 0) step = std::min(step, scratch.clearance[c] / speed[c]);
    s = std::min(1.0, s + std::max(step, kGraze / fastest));
    for (std::size_t k = 0; k < n; ++k) {
      const Joint& j = joints_[k];
      const auto child = static_cast<std::size_t>(j.child);
      if (!scratch.moved[child]) continue;
      Eigen::Isometry3d& p = scratch.poses[child];
      if (scratch.turns[k]) {
        const auto i = static_cast<std::size_t>(j.index);
        p = scratch.poses[static_cast<std::size_t>(j.parent)] * j.origin;
        p.rotate(Eigen::AngleAxisd(from[i] + s * (to[i] - from[i]), j.axis));
      } else {
        p = scratch.poses[static_cast<std::size_t>(j.parent)] * scratch.fixed[k];
      }
    }
    clearances(scratch.poses, shift, scratch.clearance, hit, &scratch.moved);
    if (hit) {
      hit.s = s;
      return hit;
    }
  }
  return hit;
}

}  // namespace cgda::sim
