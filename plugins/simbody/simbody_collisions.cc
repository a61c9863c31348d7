// SimbodySimulator's links against the world (link_collisions.h): the
// capsules and solids of its model and world, the first contact of the
// moves since the state was set, and the check of the start at load.
#include <fmt/format.h>

#include "cgda/error.h"
#include "simbody_simulator.h"
#include "simbody_state.h"

namespace cgda::sim {

LinkCollisions world_collisions(const RobotModel& model, const WorldDescription& world,
                                const std::vector<ObjectSlot>& objects, int tool_link) {
  // The solids the links stay out of: those of the objects fixed to the
  // world (one fixed to a link moves with the arm: the tool's sponge).
  // What a link carries is part of it (the spheres of the iron's sole).
  std::vector<Solid> solids;
  std::vector<LinkCapsule> carried;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const ObjectSlot& o = objects[k];
    for (const ContactSurface& c : o.entry->object->solids()) {
      if (!o.on_link) {
        solids.push_back({k, o.entry->tool_contact, c.shape, o.entry->pose * c.pose, c.half_extents_m, c.radius_m});
        continue;
      }
      const int link = model.link_index(o.entry->link, o.entry->where + ".link");
      const Eigen::Isometry3d at = o.entry->pose * c.pose;
      if (c.shape == ContactSurface::Shape::sphere)
        carried.push_back({o.entry->name, link, false, at.translation(), at.translation(), c.radius_m});
      else if (c.shape == ContactSurface::Shape::box) {
        LinkCapsule box{o.entry->name, link};
        bound_box(at, c.half_extents_m, box);
        carried.push_back(box);
      }
    }
  }
  return LinkCollisions(model, world.robot.root_offset, tool_link,
                        world.robot.tool.offset.translation(), std::move(carried), std::move(solids),
                        kLinkRadius);
}

// Each object's displacement in this state (zero for one fixed to a link).
void SimbodySimulator::shifts(std::vector<Eigen::Vector3d>& out) const {
  for (std::size_t k = 0; k < shared_->objects.size(); ++k)
    out[k] = shared_->objects[k].on_link ? Eigen::Vector3d::Zero()
                                         : shared_->objects[k].entry->object->displacement(state_of(k));
}

std::optional<Collision> SimbodySimulator::collision() const {
  const LinkHit& hit = simbody_->hit;
  if (!hit) return std::nullopt;
  const Solid& solid = shared_->collisions.solids()[static_cast<std::size_t>(hit.solid)];
  return Collision{shared_->collisions.capsules()[static_cast<std::size_t>(hit.capsule)].link,
                   shared_->objects[solid.object].entry->name, hit.depth_m, simbody_->hit_joints};
}

// A world whose objects stand inside the arm at its start would make every
// move infeasible: said at load, where it can be fixed.
void SimbodySimulator::check_start() const {
  std::vector<Eigen::Vector3d> start(shared_->objects.size());
  shifts(start);
  LinkCollisions::Scratch scratch;
  const LinkHit hit = shared_->collisions.at(q_, start, scratch);
  if (!hit) return;
  const Solid& solid = shared_->collisions.solids()[static_cast<std::size_t>(hit.solid)];
  const WorldObjectEntry& e = *shared_->objects[solid.object].entry;
  throw Error(fmt::format("{}: at the start, link '{}' of the robot is inside object '{}' ({}) by {:.1f} mm, so "
                          "every move would be infeasible: move the object ({}) or the arm (key "
                          "'robot.initial_deg')",
                          shared_->world.file.string(),
                          shared_->collisions.capsules()[static_cast<std::size_t>(hit.capsule)].link, e.name, e.type,
                          hit.depth_m * 1e3, e.where));
}

}  // namespace cgda::sim
