// SimbodySimulator::press(): force against depth for a tool pressed
// straight into one object (cgda-probe --press), apart from the simulator
// proper since no run uses it.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "simbody_simulator.h"
#include "simbody_state.h"

namespace cgda::sim {
namespace {

// Where a shape is first touched when pressed along minus its +z: the
// centre of its top, in its own frame.
Eigen::Vector3d top_of(const ContactSurface& c) {
  switch (c.shape) {
    case ContactSurface::Shape::half_space: return Eigen::Vector3d::Zero();
    case ContactSurface::Shape::box: return Eigen::Vector3d(0, 0, c.half_extents_m.z());
    case ContactSurface::Shape::sphere: return Eigen::Vector3d(0, 0, c.radius_m);
  }
  return Eigen::Vector3d::Zero();
}

const ContactSurface* sphere_of(const std::vector<ContactSurface>& surfaces) {
  for (const ContactSurface& c : surfaces)
    if (c.shape == ContactSurface::Shape::sphere) return &c;
  return nullptr;
}

}  // namespace

SimbodySimulator::Press SimbodySimulator::press(const std::string& object, std::span<const double> depths,
                                                const std::string& tool) const {
  const WorldDescription& w = shared_->world;
  const std::string where = w.file.string();
  std::string names, tools;
  const ObjectSlot* target = nullptr;
  const WorldObjectEntry* holder = nullptr;
  int held = 0;  // objects fixed to a link with a contact sphere
  for (const ObjectSlot& o : shared_->objects) {
    const WorldObjectEntry& e = *o.entry;
    names += (names.empty() ? "" : ", ") + e.name;
    if (e.name == object) target = &o;
    if (!tool.empty()) {
      if (e.name == tool) holder = &e;
    } else if (!e.link.empty() && sphere_of(e.object->contact_surfaces()) != nullptr) {
      tools += (tools.empty() ? "" : ", ") + e.name;
      holder = ++held == 1 ? &e : nullptr;
    }
  }
  if (target == nullptr)
    throw Error(fmt::format("world {} has no object named '{}'; its objects: {}", where, object,
                            names.empty() ? "none" : names));
  const WorldObjectEntry& e = *target->entry;
  if (!e.link.empty())
    throw Error(fmt::format("{}: object '{}' is fixed to link '{}': a press takes an object fixed to the world", e.where,
                            e.name, e.link));
  const std::vector<ContactSurface> surfaces = e.object->contact_surfaces();
  if (surfaces.empty())
    throw Error(fmt::format("{}: object '{}' ({}) has no contact shape: nothing presses back", e.where, e.name, e.type));
  if (!tool.empty() && holder == nullptr)
    throw Error(fmt::format("world {} has no object named '{}' to press with; its objects: {}", where, tool, names));
  if (holder == nullptr)
    throw Error(fmt::format("world {}: {}; name the tool", where,
                            held == 0 ? std::string("no object fixed to a link has a contact sphere to press with "
                                                    "(e.g. a contact_sphere with `link`)")
                                      : "several objects fixed to a link have a contact sphere: " + tools));
  const std::vector<ContactSurface> tool_surfaces = holder->object->contact_surfaces();
  const ContactSurface* tip = sphere_of(tool_surfaces);
  if (tip == nullptr)
    throw Error(fmt::format("{}: object '{}' ({}) has no contact sphere to press with", holder->where, holder->name,
                            holder->type));
  double deepest = 0;
  for (double d : depths) {
    require(std::isfinite(d) && std::abs(d) <= 10,
            fmt::format("simbody press: expected depths within +-10 m, found {}", d));
    deepest = std::max(deepest, d);
  }

  Press out;
  out.object = e.name;
  out.type = e.type;
  out.tool = holder->name;
  out.tool_radius_m = tip->radius_m;
  const Eigen::Isometry3d frame = e.pose * surfaces.front().pose;
  const std::size_t k = static_cast<std::size_t>(target - shared_->objects.data());
  const Eigen::Vector3d moved = e.object->displacement(state_of(k));
  out.normal = frame.linear().col(2);
  out.top = frame * top_of(surfaces.front()) + moved;
  // The tool alone, on a body welded to Ground at its holder; the object on
  // its slider, moved towards the tool by each depth.
  const double reach = 1.0 + deepest;
  MultibodyLink probe;
  probe.name = "probe";
  probe.mass = 1;
  probe.inertia = Eigen::Matrix3d::Identity() * 1e-3;
  MultibodyContact contact;
  MultibodySurface sphere = multibody_surface(*tip, Eigen::Isometry3d::Identity());
  sphere.pose = Eigen::Isometry3d(Eigen::Translation3d(-out.normal * reach));
  contact.on_links.emplace_back(0, sphere);
  MultibodyContact::Body body;
  body.pose = e.pose;
  for (const ContactSurface& c : surfaces) body.surfaces.push_back(multibody_surface(c, Eigen::Isometry3d::Identity()));
  contact.bodies.push_back(body);
  contact.sensor_link = 0;
  const Multibody system({probe}, out.top + out.normal * (tip->radius_m + reach), contact);
  Multibody::State state = system.default_state();
  for (double d : depths) {
    system.realize(state, {}, {moved + out.normal * d});
    const std::array<double, 6> hand = system.sensor_wrench(state);  // what holds the tool: minus the contact's
    PressSample sample;
    sample.depth_m = d;
    sample.force_n = -Eigen::Vector3d(hand[0], hand[1], hand[2]);
    sample.normal_n = sample.force_n.dot(out.normal);
    out.samples.push_back(sample);
  }
  return out;
}

}  // namespace cgda::sim
