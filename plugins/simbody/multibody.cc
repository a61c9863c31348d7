#include "multibody.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Simbody.h>

namespace cgda::sim {
namespace {

SimTK::Vec3 vec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d vec3(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }
SimTK::Transform transform(const Eigen::Isometry3d& t) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = t.linear()(i, j);
  return SimTK::Transform(SimTK::Rotation(m, true), vec3(Eigen::Vector3d(t.translation())));
}
Eigen::Isometry3d isometry(const SimTK::Transform& x) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.linear()(i, j) = x.R().asMat33()(i, j);
  t.translation() = vec3(x.p());
  return t;
}

// Rigid-body description of a link (Simbody wants the inertia about the body origin).
SimTK::Body::Rigid rigid_body(const MultibodyLink& link) {
  // Simbody needs mass on every moving body; a massless URDF link gets a
  // token 1 g so the system stays well posed (no result here depends on it).
  const double m = link.mass > 0 ? link.mass : 1e-3;
  const Eigen::Matrix3d& i = link.inertia;
  SimTK::Inertia i_com = link.mass > 0 ? SimTK::Inertia(SimTK::Mat33(i(0, 0), i(0, 1), i(0, 2), i(1, 0), i(1, 1),
                                                                       i(1, 2), i(2, 0), i(2, 1), i(2, 2)))
                                       : SimTK::Inertia(1e-6);
  const SimTK::Vec3 com = vec3(link.com);
  return SimTK::Body::Rigid(SimTK::MassProperties(m, com, i_com.shiftFromMassCenter(com, m)));
}

// Simbody's half-space is the solid x > 0 of its frame: turning x to -z
// makes it the solid below the xy plane.
const SimTK::Rotation kHalfSpaceDown(SimTK::Pi / 2, SimTK::YAxis);

void add_surface(SimTK::Body::Rigid& body, const MultibodySurface& m) {
  const SimTK::ContactMaterial material(m.stiffness, m.dissipation, m.friction, m.friction, 0.0);
  switch (m.shape) {
    case MultibodySurface::Shape::half_space:
      body.addContactSurface(transform(m.pose) * SimTK::Transform(kHalfSpaceDown),
                             SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material));
      break;
    case MultibodySurface::Shape::sphere:
      body.addContactSurface(transform(m.pose),
                             SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(m.radius), material));
      break;
    case MultibodySurface::Shape::box: {
      // Edges of about 1 cm: a 3 cm sphere pressing a few millimetres deep
      // then covers several faces (elastic-foundation contact acts per face).
      const int resolution = std::clamp(static_cast<int>(std::ceil(m.half_extents.maxCoeff() / 0.01)), 1, 100);
      const SimTK::PolygonalMesh mesh = SimTK::PolygonalMesh::createBrickMesh(vec3(m.half_extents), resolution);
      body.addContactSurface(transform(m.pose),
                             SimTK::ContactSurface(SimTK::ContactGeometry::TriangleMesh(mesh), material, 0.01));
      break;
    }
  }
}

}  // namespace

struct Multibody::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  std::vector<SimTK::MobilizedBodyIndex> link_body;
  std::vector<SimTK::MobilizedBodyIndex> joint_body;
  std::vector<SimTK::MobilizedBodyIndex> world_body;
  std::vector<int> sensed_surfaces;  // tracker indexes of the shapes the sensor reads
  int sensor_link = -1;
  Eigen::Isometry3d sensor_offset = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Matrix3d> world_rotation;  // of each world body's pose
  SimTK::State default_state;
};

struct Multibody::State::Impl {
  SimTK::State state;
};

Multibody::State::State() : impl_(std::make_unique<Impl>()) {}
Multibody::State::~State() = default;
Multibody::State::State(const State& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Multibody::State& Multibody::State::operator=(const State& other) {
  *impl_ = *other.impl_;
  return *this;
}

Multibody::Multibody(const std::vector<MultibodyLink>& links, const Eigen::Vector3d& root_offset,
                     const MultibodyContact& contact)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.sensor_link = contact.sensor_link;
  s.sensor_offset = contact.sensor_offset;
  // Gravity, for a complete model; the arm is position controlled, so only
  // contact forces are ever read from this system.
  SimTK::Force::Gravity(s.forces, s.matter, -SimTK::ZAxis, 9.81);
  int joints = 0;
  for (const auto& l : links) joints += l.movable ? 1 : 0;
  s.link_body.assign(links.size(), SimTK::MobilizedBodyIndex());
  s.joint_body.assign(static_cast<std::size_t>(joints), SimTK::MobilizedBodyIndex());
  // The links the sensor carries (itself included): parents come first.
  std::vector<bool> sensed(links.size(), false);
  for (std::size_t li = 0; li < links.size(); ++li)
    sensed[li] = static_cast<int>(li) == contact.sensor_link ||
                 (links[li].parent >= 0 && sensed[static_cast<std::size_t>(links[li].parent)]);
  std::vector<std::pair<int, int>> sensed_on_link;  // (link, surface number on it)
  for (std::size_t li = 0; li < links.size(); ++li) {
    const MultibodyLink& link = links[li];
    SimTK::Body::Rigid body = rigid_body(link);
    int on_this = 0;
    for (const auto& [l, surface] : contact.on_links) {
      if (l != static_cast<int>(li)) continue;
      add_surface(body, surface);
      if (sensed[li]) sensed_on_link.emplace_back(l, on_this);
      ++on_this;
    }
    if (link.parent < 0) {
      // Ground is the demonstrations' root frame; the root link is welded to
      // it at the documented offset.
      SimTK::MobilizedBody::Weld root(s.matter.Ground(), SimTK::Transform(vec3(root_offset)), body,
                                      SimTK::Transform());
      s.link_body[li] = root.getMobilizedBodyIndex();
      continue;
    }
    SimTK::MobilizedBody& parent = s.matter.updMobilizedBody(s.link_body[static_cast<std::size_t>(link.parent)]);
    if (link.movable) {
      // A Pin turns about the common z of its two frames: align z with the URDF axis.
      const SimTK::Rotation align(SimTK::UnitVec3(vec3(link.axis)), SimTK::ZAxis);
      SimTK::MobilizedBody::Pin pin(parent, transform(link.origin) * SimTK::Transform(align), body,
                                    SimTK::Transform(align));
      // Joint limits as stiff stops: they act whenever the system is
      // integrated; mental moves clamp targets to the same limits.
      SimTK::Force::MobilityLinearStop(s.forces, pin, SimTK::MobilizerQIndex(0), 1e4, 1.0, link.lower, link.upper);
      s.link_body[li] = pin.getMobilizedBodyIndex();
      s.joint_body[static_cast<std::size_t>(link.joint_index)] = pin.getMobilizedBodyIndex();
    } else {
      SimTK::MobilizedBody::Weld weld(parent, transform(link.origin), body, SimTK::Transform());
      s.link_body[li] = weld.getMobilizedBodyIndex();
    }
  }
  for (const MultibodyContact::Body& b : contact.bodies) {
    // A world body on a Translation mobilizer, so that an intervention can
    // move it. Both mobilizer frames are turned x-up (x along Ground's z):
    // the iron board's top was built so, on a slider along Ground's z, and
    // its contact force stays the same to the last bit.
    SimTK::Body::Rigid body(SimTK::MassProperties(5.0, SimTK::Vec3(0), SimTK::Inertia(0.1)));
    for (const MultibodySurface& surface : b.surfaces) add_surface(body, surface);
    const SimTK::Rotation x_up(-SimTK::Pi / 2, SimTK::YAxis);
    SimTK::MobilizedBody::Translation slide(s.matter.Ground(), transform(b.pose) * SimTK::Transform(x_up), body,
                                            SimTK::Transform(x_up));
    s.world_body.push_back(slide.getMobilizedBodyIndex());
  }
  s.system.realizeTopology();
  s.default_state = s.system.getDefaultState();
  s.system.realizeModel(s.default_state);  // allocates q and u
  for (const auto& [link, k] : sensed_on_link)
    s.sensed_surfaces.push_back(
        static_cast<int>(s.tracker.getContactSurfaceIndex(s.link_body[static_cast<std::size_t>(link)], k)));
  s.world_rotation.clear();
  for (const MultibodyContact::Body& b : contact.bodies) s.world_rotation.push_back(b.pose.linear());
}

Multibody::~Multibody() = default;

Multibody::State Multibody::default_state() const {
  State st;
  st.impl_->state = impl_->default_state;
  return st;
}

void Multibody::realize(State& st, const std::vector<double>& q,
                        const std::vector<Eigen::Vector3d>& displacements) const {
  const Impl& s = *impl_;
  SimTK::State& state = st.impl_->state;
  for (std::size_t i = 0; i < q.size(); ++i) s.matter.getMobilizedBody(s.joint_body[i]).setOneQ(state, 0, q[i]);
  for (std::size_t b = 0; b < s.world_body.size(); ++b) {
    // The displacement in the x-up mobilizer frame: its axes are the body
    // pose's z, y and -x, written out exactly (no rounding for the common
    // upright body).
    const Eigen::Vector3d d = s.world_rotation[b].transpose() * displacements[b];
    const SimTK::MobilizedBody& body = s.matter.getMobilizedBody(s.world_body[b]);
    body.setOneQ(state, 0, d.z());
    body.setOneQ(state, 1, d.y());
    body.setOneQ(state, 2, -d.x());
  }
  state.updU() = 0;
  s.system.realize(state, SimTK::Stage::Velocity);
}

Eigen::Isometry3d Multibody::link_pose(const State& st, int link) const {
  return isometry(impl_->matter.getMobilizedBody(impl_->link_body[static_cast<std::size_t>(link)])
                      .getBodyTransform(st.impl_->state));
}

std::array<double, 6> Multibody::sensor_wrench(const State& st) const {
  std::array<double, 6> w{};
  const Impl& s = *impl_;
  if (s.sensor_link < 0) return w;
  const SimTK::State& state = st.impl_->state;
  const SimTK::ContactSnapshot& snapshot = s.tracker.getActiveContacts(state);
  const Eigen::Vector3d sensor = (link_pose(st, s.sensor_link) * s.sensor_offset).translation();
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  auto is_sensed = [&](SimTK::ContactSurfaceIndex i) {
    return std::find(s.sensed_surfaces.begin(), s.sensed_surfaces.end(), static_cast<int>(i)) !=
           s.sensed_surfaces.end();
  };
  for (int k = 0; k < s.contact.getNumContactForces(state); ++k) {
    const SimTK::ContactForce& f = s.contact.getContactForce(state, k);
    const SimTK::Contact& c = snapshot.getContactById(f.getContactId());
    // The force on the sensed shape (a contact between two sensed shapes
    // is internal to what the sensor carries: it cancels).
    double sign = 0;
    if (is_sensed(c.getSurface2())) sign += 1;
    if (is_sensed(c.getSurface1())) sign -= 1;
    if (sign == 0) continue;
    const Eigen::Vector3d on_tool = sign * vec3(f.getForceOnSurface2()[1]);
    force += on_tool;
    moment += sign * vec3(f.getForceOnSurface2()[0]) + (vec3(f.getContactPoint()) - sensor).cross(on_tool);
  }
  // In static equilibrium (tool weight tared) the hand holds what it
  // carries against the contacts: it applies minus the contact wrench, and
  // that is what the wrist sensor reads.
  for (int k = 0; k < 3; ++k) {
    w[static_cast<std::size_t>(k)] = -force[k];
    w[static_cast<std::size_t>(k + 3)] = -moment[k];
  }
  return w;
}

}  // namespace cgda::sim
