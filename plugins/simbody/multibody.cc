#include "multibody.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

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

// Simbody's contact shapes of a body: spheres and half-spaces (boxes are
// BoxContact's, below).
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
    case MultibodySurface::Shape::box: break;
  }
}

// Sphere-box contact. Simbody 3.7 has no sphere-brick pair: its Brick meets
// only half-spaces, and a brick as a TriangleMesh (elastic foundation) gave
// a force whose sign flipped with depth (each triangle pushes along its own
// normal: once the sphere is deeper than the mesh's half thickness the far
// faces win; measured on a table: -8 N at 5 mm, +62 N at 40 mm). So a box
// meets spheres through this penalty force, with the law Simbody applies
// between a sphere and a half-space (HertzCircular): the materials' 2/3
// powers of stiffness in series, k = (s1^(2/3) s2^(2/3) / (s1^(2/3) +
// s2^(2/3)))^(3/2) [Pa], F = 4/3 k sqrt(r) x^1.5 (1 + 1.5 c xdot), x the
// penetration [m], r the sphere's radius, c the dissipations weighted by
// the same fractions. A box's face so presses exactly as a half-space of
// the same material does. Friction is not modelled here: the mind's states
// have zero speed, where Simbody's friction is zero too.
//
// The normal: outside the box, from the box's nearest point to the sphere's
// centre. Inside, a stateless nearest-face rule would flip as the centre
// crosses the box's mid-plane (by symmetry, any rule that sees only the two
// shapes must be zero or flip there). But the sphere is held by its body
// (a hand, a wrist), which cannot be inside the table: the sphere came in
// through the face the segment from its body's origin to its centre
// crosses, and that face pushes it back out, with x = r + how far the
// centre is below that face. Pressed straight into a face, the force so
// grows monotonically and keeps its sign until the centre leaves through
// the far side (a press of the box's full thickness plus the radius). Only
// a body origin inside the box falls back to the nearest face.
struct BoxSphere {
  SimTK::MobilizedBodyIndex box_body, sphere_body;
  bool box_sensed = false, sphere_sensed = false;  // on the links the wrist sensor carries
  SimTK::Transform box_pose, sphere_pose;  // in their bodies
  SimTK::Vec3 half;
  double radius = 0;
  double stiffness = 0, dissipation = 0;  // combined
  double box_share = 0;                   // the fraction of the deformation the box takes
};

struct BoxTouch {
  SimTK::Vec3 point, force_on_sphere;  // Ground
  double potential_energy = 0;
  SimTK::MobilizedBodyIndex box_body, sphere_body;
  bool box_sensed = false, sphere_sensed = false;
};

class BoxContact {
 public:
  BoxContact(const SimTK::SimbodyMatterSubsystem& matter, std::vector<BoxSphere> pairs)
      : matter_(matter), pairs_(std::move(pairs)) {}

  // The touching pairs of a state realized through Velocity.
  std::vector<BoxTouch> touches(const SimTK::State& state) const {
    std::vector<BoxTouch> out;
    for (const BoxSphere& p : pairs_) {
      const SimTK::MobilizedBody& box = matter_.getMobilizedBody(p.box_body);
      const SimTK::MobilizedBody& ball = matter_.getMobilizedBody(p.sphere_body);
      const SimTK::Transform x_gb = box.getBodyTransform(state) * p.box_pose;
      const SimTK::Transform x_gs = ball.getBodyTransform(state);
      const SimTK::Vec3 c = ~x_gb * (x_gs * p.sphere_pose.p());  // centre, box frame
      const SimTK::Vec3 holder = ~x_gb * x_gs.p();               // its body's origin, box frame
      SimTK::Vec3 n(0);
      double x = 0;
      if (!inside(c, p.half)) {
        SimTK::Vec3 q;
        for (int k = 0; k < 3; ++k) q[k] = std::clamp(c[k], -p.half[k], p.half[k]);
        const double d = (c - q).norm();
        if (!(d < p.radius) || d == 0) continue;
        n = (c - q) / d;
        x = p.radius - d;
      } else {
        const auto [axis, sign] = entry_face(holder, c, p.half);
        n[axis] = sign;
        x = p.radius + (p.half[axis] - sign * c[axis]);
      }
      const SimTK::Vec3 n_g = x_gb.R() * n;
      // Where the force acts: on the sphere's undeformed surface when the
      // box takes all the deformation, on the box's face when the sphere does.
      const SimTK::Vec3 point = x_gs * p.sphere_pose.p() + (-(p.radius) + x * (1 - p.box_share)) * n_g;
      const SimTK::Vec3 v_ball = ball.findStationVelocityInGround(state, ~ball.getBodyTransform(state) * point);
      const SimTK::Vec3 v_box = box.findStationVelocityInGround(state, ~box.getBodyTransform(state) * point);
      const double x_dot = -SimTK::dot(v_ball - v_box, n_g);
      const double hertz = 4.0 / 3.0 * p.stiffness * std::sqrt(p.radius) * std::pow(x, 1.5);
      const double f = std::max(0.0, hertz * (1 + 1.5 * p.dissipation * x_dot));
      out.push_back({point, f * n_g, 0.4 * hertz * x, p.box_body, p.sphere_body, p.box_sensed, p.sphere_sensed});
    }
    return out;
  }

  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }

 private:
  static bool inside(const SimTK::Vec3& c, const SimTK::Vec3& h) {
    return std::abs(c[0]) <= h[0] && std::abs(c[1]) <= h[1] && std::abs(c[2]) <= h[2];
  }
  // The face (axis, outward sign) the segment holder -> c enters the box
  // through (c inside); the nearest face when the holder is inside too.
  static std::pair<int, double> entry_face(const SimTK::Vec3& holder, const SimTK::Vec3& c, const SimTK::Vec3& h) {
    if (inside(holder, h)) {
      int axis = 0;
      for (int k = 1; k < 3; ++k)
        if (h[k] - std::abs(c[k]) < h[axis] - std::abs(c[axis])) axis = k;
      return {axis, c[axis] >= 0 ? 1.0 : -1.0};
    }
    const SimTK::Vec3 dir = c - holder;
    int axis = -1;
    double enter = -SimTK::Infinity;
    for (int k = 0; k < 3; ++k) {
      if (dir[k] == 0) continue;  // the holder is then within this slab
      const double t = ((dir[k] > 0 ? -h[k] : h[k]) - holder[k]) / dir[k];
      if (t > enter) enter = t, axis = k;
    }
    return {axis, dir[axis] > 0 ? -1.0 : 1.0};
  }

  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<BoxSphere> pairs_;
};

// A shape placed on its mobilized body, for pairing boxes with spheres.
struct Placed {
  MultibodySurface surface;
  SimTK::MobilizedBodyIndex body;
  bool sensed = false;
};

std::vector<BoxSphere> box_sphere_pairs(const std::vector<Placed>& shapes) {
  std::vector<BoxSphere> out;
  for (const Placed& box : shapes) {
    if (box.surface.shape != MultibodySurface::Shape::box) continue;
    for (const Placed& ball : shapes) {
      if (ball.surface.shape != MultibodySurface::Shape::sphere || ball.body == box.body) continue;
      BoxSphere p;
      p.box_body = box.body;
      p.sphere_body = ball.body;
      p.box_sensed = box.sensed;
      p.sphere_sensed = ball.sensed;
      p.box_pose = transform(box.surface.pose);
      p.sphere_pose = transform(ball.surface.pose);
      p.half = vec3(box.surface.half_extents);
      p.radius = ball.surface.radius;
      // As HertzCircular combines two materials (see BoxContact).
      const double kb = std::pow(box.surface.stiffness, 2.0 / 3), ks = std::pow(ball.surface.stiffness, 2.0 / 3);
      p.box_share = ks / (kb + ks);
      p.stiffness = std::pow(kb * p.box_share, 1.5);
      p.dissipation = box.surface.dissipation * p.box_share + ball.surface.dissipation * (1 - p.box_share);
      out.push_back(p);
    }
  }
  return out;
}

// BoxContact as a force of the system, so that it acts wherever the
// system is integrated, as Simbody's own contact does.
class BoxContactForce final : public SimTK::Force::Custom::Implementation {
 public:
  explicit BoxContactForce(std::shared_ptr<const BoxContact> contact) : contact_(std::move(contact)) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    for (const BoxTouch& t : contact_->touches(state)) {
      for (const auto& [body, sign] : {std::pair(t.sphere_body, 1.0), std::pair(t.box_body, -1.0)}) {
        const SimTK::MobilizedBody& b = contact_->matter().getMobilizedBody(body);
        b.applyForceToBodyPoint(state, ~b.getBodyTransform(state) * t.point, sign * t.force_on_sphere, body_forces);
      }
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    double e = 0;
    for (const BoxTouch& t : contact_->touches(state)) e += t.potential_energy;
    return e;
  }

 private:
  std::shared_ptr<const BoxContact> contact_;
};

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
  std::shared_ptr<const BoxContact> box_contact;  // null without sphere-box pairs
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
  std::vector<Placed> placed;                       // every shape, on its mobilized body
  for (std::size_t li = 0; li < links.size(); ++li) {
    const MultibodyLink& link = links[li];
    SimTK::Body::Rigid body = rigid_body(link);
    int on_this = 0;
    std::vector<MultibodySurface> here;
    for (const auto& [l, surface] : contact.on_links) {
      if (l != static_cast<int>(li)) continue;
      here.push_back(surface);
      if (surface.shape == MultibodySurface::Shape::box) continue;  // not Simbody's: BoxContact's
      add_surface(body, surface);
      if (sensed[li]) sensed_on_link.emplace_back(l, on_this);
      ++on_this;
    }
    auto place = [&](SimTK::MobilizedBodyIndex index) {
      for (const MultibodySurface& m : here) placed.push_back({m, index, sensed[li]});
    };
    if (link.parent < 0) {
      // Ground is the demonstrations' root frame; the root link is welded to
      // it at the documented offset.
      SimTK::MobilizedBody::Weld root(s.matter.Ground(), SimTK::Transform(vec3(root_offset)), body,
                                      SimTK::Transform());
      s.link_body[li] = root.getMobilizedBodyIndex();
      place(s.link_body[li]);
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
      place(s.link_body[li]);
      s.joint_body[static_cast<std::size_t>(link.joint_index)] = pin.getMobilizedBodyIndex();
    } else {
      SimTK::MobilizedBody::Weld weld(parent, transform(link.origin), body, SimTK::Transform());
      s.link_body[li] = weld.getMobilizedBodyIndex();
      place(s.link_body[li]);
    }
  }
  for (const MultibodyContact::Body& b : contact.bodies) {
    // A world body on a Translation mobilizer, so that an intervention can
    // move it. Both mobilizer frames are turned x-up (x along Ground's z):
    // the iron board's top was built so, on a slider along Ground's z, and
    // its contact force stays the same to the last bit.
    SimTK::Body::Rigid body(SimTK::MassProperties(5.0, SimTK::Vec3(0), SimTK::Inertia(0.1)));
    for (const MultibodySurface& surface : b.surfaces) add_surface(body, surface);  // boxes: BoxContact's
    const SimTK::Rotation x_up(-SimTK::Pi / 2, SimTK::YAxis);
    SimTK::MobilizedBody::Translation slide(s.matter.Ground(), transform(b.pose) * SimTK::Transform(x_up), body,
                                            SimTK::Transform(x_up));
    s.world_body.push_back(slide.getMobilizedBodyIndex());
    for (const MultibodySurface& surface : b.surfaces) placed.push_back({surface, slide.getMobilizedBodyIndex(), false});
  }
  // Only worlds with a box and a sphere get the force: the others' system
  // stays exactly what it was.
  if (std::vector<BoxSphere> pairs = box_sphere_pairs(placed); !pairs.empty()) {
    s.box_contact = std::make_shared<BoxContact>(s.matter, std::move(pairs));
    SimTK::Force::Custom(s.forces, new BoxContactForce(s.box_contact));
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
  if (s.box_contact) {
    for (const BoxTouch& t : s.box_contact->touches(state)) {
      const double sign = (t.sphere_sensed ? 1.0 : 0.0) - (t.box_sensed ? 1.0 : 0.0);
      if (sign == 0) continue;
      const Eigen::Vector3d on_tool = sign * vec3(t.force_on_sphere);
      force += on_tool;
      moment += (vec3(t.point) - sensor).cross(on_tool);
    }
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
