#include "multibody.h"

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

}  // namespace

struct Multibody::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  std::vector<SimTK::MobilizedBodyIndex> link_body;
  std::vector<SimTK::MobilizedBodyIndex> joint_body;
  SimTK::MobilizedBodyIndex board_body;
  SimTK::ContactSurfaceIndex iron_surface;
  std::optional<ContactSetup> setup;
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
                     const std::optional<ContactSetup>& contact)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.setup = contact;
  // Gravity, for a complete model; the arm is position controlled, so only
  // contact forces are ever read from this system.
  SimTK::Force::Gravity(s.forces, s.matter, -SimTK::ZAxis, 9.81);
  int joints = 0;
  for (const auto& l : links) joints += l.movable ? 1 : 0;
  s.link_body.assign(links.size(), SimTK::MobilizedBodyIndex());
  s.joint_body.assign(static_cast<std::size_t>(joints), SimTK::MobilizedBodyIndex());
  for (std::size_t li = 0; li < links.size(); ++li) {
    const MultibodyLink& link = links[li];
    SimTK::Body::Rigid body = rigid_body(link);
    if (contact && static_cast<int>(li) == contact->tool_link) {
      body.addContactSurface(
          SimTK::Transform(vec3(contact->sole_centre)),
          SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(contact->sole_radius),
                                SimTK::ContactMaterial(contact->stiffness, contact->dissipation, contact->friction,
                                                       contact->friction, 0.0)));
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
  if (contact) {
    // The board's top: a half-space (occupies x > 0 of its frame, so that
    // frame's x is turned to Ground's -z) on a slider along Ground's z, so
    // the board can be raised or lowered. The board's body frame stays
    // parallel to Ground (both slider frames carry the same rotation).
    SimTK::Body::Rigid board(SimTK::MassProperties(5.0, SimTK::Vec3(0), SimTK::Inertia(0.1)));
    board.addContactSurface(
        SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis)),
        SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(),
                              SimTK::ContactMaterial(contact->stiffness, contact->dissipation, contact->friction,
                                                     contact->friction, 0.0)));
    const SimTK::Rotation x_up(-SimTK::Pi / 2, SimTK::YAxis);
    SimTK::MobilizedBody::Slider slider(s.matter.Ground(),
                                        SimTK::Transform(x_up, SimTK::Vec3(0, 0, contact->board_top_z)), board,
                                        SimTK::Transform(x_up));
    s.board_body = slider.getMobilizedBodyIndex();
  }
  s.system.realizeTopology();
  s.default_state = s.system.getDefaultState();
  s.system.realizeModel(s.default_state);  // allocates q and u
  if (contact)
    s.iron_surface = s.tracker.getContactSurfaceIndex(s.link_body[static_cast<std::size_t>(contact->tool_link)], 0);
}

Multibody::~Multibody() = default;

Multibody::State Multibody::default_state() const {
  State st;
  st.impl_->state = impl_->default_state;
  return st;
}

void Multibody::realize(State& st, const std::vector<double>& q, double board_offset) const {
  const Impl& s = *impl_;
  SimTK::State& state = st.impl_->state;
  for (std::size_t i = 0; i < q.size(); ++i) s.matter.getMobilizedBody(s.joint_body[i]).setOneQ(state, 0, q[i]);
  if (s.setup) s.matter.getMobilizedBody(s.board_body).setOneQ(state, 0, board_offset);
  state.updU() = 0;
  s.system.realize(state, SimTK::Stage::Velocity);
}

Eigen::Isometry3d Multibody::link_pose(const State& st, int link) const {
  return isometry(impl_->matter.getMobilizedBody(impl_->link_body[static_cast<std::size_t>(link)])
                      .getBodyTransform(st.impl_->state));
}

std::array<double, 6> Multibody::hand_wrench_on_tool(const State& st) const {
  std::array<double, 6> w{};
  const Impl& s = *impl_;
  if (!s.setup) return w;
  const SimTK::State& state = st.impl_->state;
  const SimTK::ContactSnapshot& snapshot = s.tracker.getActiveContacts(state);
  const Eigen::Vector3d sensor = (link_pose(st, s.setup->sensor_link) * s.setup->sensor_offset).translation();
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  const int iron = static_cast<int>(s.iron_surface);
  for (int k = 0; k < s.contact.getNumContactForces(state); ++k) {
    const SimTK::ContactForce& f = s.contact.getContactForce(state, k);
    const SimTK::Contact& c = snapshot.getContactById(f.getContactId());
    double sign = 0;  // the force on the iron's surface
    if (static_cast<int>(c.getSurface2()) == iron) sign = 1;
    if (static_cast<int>(c.getSurface1()) == iron) sign = -1;
    const Eigen::Vector3d on_iron = sign * vec3(f.getForceOnSurface2()[1]);
    force += on_iron;
    moment += sign * vec3(f.getForceOnSurface2()[0]) + (vec3(f.getContactPoint()) - sensor).cross(on_iron);
  }
  // In static equilibrium (tool weight tared) the hand holds the iron against
  // the contact: it applies minus the contact wrench, and that is what the
  // wrist sensor reads.
  for (int k = 0; k < 3; ++k) {
    w[static_cast<std::size_t>(k)] = -force[k];
    w[static_cast<std::size_t>(k + 3)] = -moment[k];
  }
  return w;
}

}  // namespace cgda::sim
