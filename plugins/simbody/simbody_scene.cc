// SimbodySimulator::scene(): what cgda-view draws of the mental state. The
// links come from the URDF's joint origins (TEO's model has no <visual>
// geometry): a capsule from each joint to the next, so what is drawn is the
// same chain the tool's path is computed on.
#include <cmath>

#include <Eigen/Geometry>

#include "simbody_simulator.h"
#include "simbody_state.h"

namespace cgda::sim {
namespace {

// Joints closer than this to their parent's frame draw no segment (TEO's
// wrist joints share one origin).
constexpr double kShortestLink = 1e-3;  // [m]

}  // namespace

Scene SimbodySimulator::scene() const {
  const RobotModel& model = shared_->model;
  const WorldDescription& world = shared_->world;
  Scene s;
  s.joints = q_;
  s.tool = tool_position();

  // Link poses in the root frame, parents first (the model's joint order).
  std::vector<Eigen::Isometry3d> link_pose(model.links().size(), Eigen::Isometry3d::Identity());
  link_pose[0] = Eigen::Translation3d(world.robot.root_offset);
  for (const ModelJoint& j : model.joints()) {
    const int parent = model.link_index(j.parent_link, "scene"), child = model.link_index(j.child_link, "scene");
    Eigen::Isometry3d pose = link_pose[static_cast<std::size_t>(parent)] * j.origin;
    if (j.movable) pose.rotate(Eigen::AngleAxisd(q_[static_cast<std::size_t>(j.index)], j.axis));
    link_pose[static_cast<std::size_t>(child)] = pose;
    // A link with <visual> shapes is drawn as them; one without, as a
    // capsule from its parent's joint to its own.
    if (!model.links()[static_cast<std::size_t>(child)].visuals.empty()) continue;
    const Eigen::Vector3d a = link_pose[static_cast<std::size_t>(parent)].translation(), b = pose.translation();
    if ((b - a).norm() >= kShortestLink) s.links.push_back({j.child_link, a, b, kLinkRadius});
  }
  for (std::size_t k = 0; k < model.links().size(); ++k)
    for (const ModelVisual& v : model.links()[k].visuals) {
      SceneShape shape;
      shape.pose = link_pose[k] * v.origin;
      shape.rgb = v.rgb;
      switch (v.shape) {
        case ModelVisual::Shape::box: shape.kind = SceneShape::Kind::box, shape.half_extents = v.size / 2; break;
        case ModelVisual::Shape::cylinder:
          shape.kind = SceneShape::Kind::cylinder, shape.radius = v.radius;
          shape.half_extents = Eigen::Vector3d(v.radius, v.radius, v.length / 2);
          break;
        case ModelVisual::Shape::sphere: shape.kind = SceneShape::Kind::sphere, shape.radius = v.radius; break;
      }
      s.visuals.push_back(std::move(shape));
      s.visual_links.push_back(model.links()[k].name);
    }
  // The tool: from its link's origin to the tool point.
  const Eigen::Vector3d tool_link = link_pose[static_cast<std::size_t>(shared_->tool_link)].translation();
  if ((s.tool - tool_link).norm() >= kShortestLink) s.links.push_back({"tool", tool_link, s.tool, kLinkRadius * 0.6});

  const Eigen::Vector3d tool_start = shared_->tool_chain.position(shared_->initial);
  for (std::size_t k = 0; k < shared_->objects.size(); ++k) {
    const ObjectSlot& o = shared_->objects[k];
    const std::span<const double> state = state_of(k);
    SceneObject obj;
    obj.name = o.entry->name;
    obj.type = o.entry->type;
    obj.watched = o.watched;
    o.entry->object->shapes(state, obj.shapes);
    const Eigen::Isometry3d root_from_object =
        o.on_link ? o.chain.pose(q_)
                  : Eigen::Translation3d(o.entry->object->displacement(state)) * o.entry->pose;
    for (SceneShape& shape : obj.shapes) {
      shape.pose = root_from_object * shape.pose;
      // A plane stands for an unbounded surface (a board's top): its patch
      // is drawn where the tool works, under the tool's start.
      if (shape.kind == SceneShape::Kind::plane) {
        const Eigen::Vector3d n = shape.pose.linear().col(2), at = shape.pose.translation();
        shape.pose.translation() = tool_start - n * n.dot(tool_start - at);
      }
    }
    s.objects.push_back(std::move(obj));
  }

  if (world.camera) {
    const CameraView v = world.camera->view(Eigen::Isometry3d::Identity());
    s.has_camera = true;
    s.camera = {v.width, v.height, v.fx, v.cx, v.cy, v.camera_to_object};
  }
  return s;
}

}  // namespace cgda::sim
