#include "simbody_simulator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/input_file.h"
#include "multibody.h"
#include "simbody_state.h"
#include "virtual_camera.h"

namespace cgda::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The model's links (parents first) with the joint that carries each.
std::vector<MultibodyLink> multibody_links(const RobotModel& model) {
  std::vector<MultibodyLink> out;
  for (const ModelLink& l : model.links()) {
    MultibodyLink m;
    m.name = l.name;
    m.mass = l.mass;
    m.com = l.com;
    m.inertia = l.inertia;
    if (l.parent_joint >= 0) {
      const ModelJoint& j = model.joints()[static_cast<std::size_t>(l.parent_joint)];
      m.parent = model.link_index(j.parent_link, "model");
      m.movable = j.movable;
      m.origin = j.origin;
      m.axis = j.axis;
      m.lower = j.lower;
      m.upper = j.upper;
      m.joint_index = j.index;
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace

MultibodySurface multibody_surface(const ContactSurface& c, const Eigen::Isometry3d& frame) {
  MultibodySurface m;
  switch (c.shape) {
    case ContactSurface::Shape::half_space: m.shape = MultibodySurface::Shape::half_space; break;
    case ContactSurface::Shape::box: m.shape = MultibodySurface::Shape::box; break;
    case ContactSurface::Shape::sphere: m.shape = MultibodySurface::Shape::sphere; break;
  }
  m.pose = frame * c.pose;
  m.half_extents = c.half_extents_m;
  m.radius = c.radius_m;
  m.stiffness = c.stiffness_pa;
  m.dissipation = c.dissipation_s_per_m;
  m.friction = c.friction;
  return m;
}

namespace {

// Boxes meet spheres only (multibody.h): refuses a world where a box and a
// half-space or another box could meet, i.e. where one of the two moves
// with the arm (shapes fixed to the world stay where they are).
void check_box_pairs(const WorldDescription& world) {
  auto has = [](const WorldObjectEntry& e, auto pred) {
    const auto surfaces = e.object->contact_surfaces();
    return std::any_of(surfaces.begin(), surfaces.end(), pred);
  };
  auto box = [](const ContactSurface& c) { return c.shape == ContactSurface::Shape::box; };
  auto flat = [](const ContactSurface& c) { return c.shape != ContactSurface::Shape::sphere; };
  for (const WorldObjectEntry& a : world.objects) {
    if (!has(a, box)) continue;
    for (const WorldObjectEntry& b : world.objects) {
      if (&a == &b || (a.link.empty() && b.link.empty()) || !has(b, flat)) continue;
      throw Error(fmt::format("{}: object '{}' ({}) has a box, and object '{}' ({}) a half-space or box it could meet "
                              "as the arm moves: a box meets spheres only (e.g. a contact_sphere), so that contact "
                              "would exert no force",
                              a.where, a.name, a.type, b.name, b.type));
    }
  }
}
}  // namespace

void SimbodySimulator::Options::visit(Keys& keys) {
  keys("model", model, "the robot's URDF", {.required = true});
  keys("world", world, "the world file (configs/worlds/README.md)", {.required = true});
  keys("check_reach", check_reach,
       "check at load that the tool reaches every part of the objects that follow it within the world's [reach] "
       "ranges");
}

PluginDescription SimbodySimulator::describe() {
  return {"TEO's mental model: the URDF robot in Simbody and a world file of objects (object plugins), a camera "
          "and a wrist force/torque sensor",
          declared_keys<Options>(),
          {"ee_x, ee_y, ee_z; each object's features (painted_percent); fx, fy, fz, tx, ty, tz with a wrist sensor"}};
}

SimbodySimulator::SimbodySimulator(const Config& config) : SimbodySimulator(read_keys<Options>(config)) {}

SimbodySimulator::SimbodySimulator(const Options& keys) : SimbodySimulator(keys.model, keys.world, keys.check_reach) {}

namespace {

// What makes two simulators' read-only part the same: the same URDF and
// world files, read to the same bytes, and the same reach check.
struct WorldKey {
  std::filesystem::path model, world;
  std::string model_text, world_text;
  bool check = true;
  auto operator<=>(const WorldKey&) const = default;
};

// The worlds built in this process, while a simulator still holds them.
std::mutex world_cache_mutex;
std::map<WorldKey, std::weak_ptr<const void>> world_cache;

// The key of these files, or none when one of them cannot be read (then
// the simulator is built, and fails, the usual way, with its own message).
std::optional<WorldKey> world_key(const std::filesystem::path& model, const std::filesystem::path& world, bool check) {
  try {
    std::error_code ec;
    WorldKey key{std::filesystem::weakly_canonical(model, ec), std::filesystem::weakly_canonical(world, ec),
                 read_input(model, "the robot model", kMaxModelBytes),
                 read_input(world, "the world file", kMaxConfigBytes), check};
    return key;
  } catch (const Error&) {
    return std::nullopt;
  }
}

}  // namespace

SimbodySimulator::SimbodySimulator(const std::filesystem::path& model_file, const std::filesystem::path& world_file,
                                   bool check)
    : simbody_(std::make_unique<SimbodyState>()) {
  // One world per process for the same files: the mind and the simulated
  // robot name the same URDF and world, and share its read-only part, as
  // clones do, instead of building and reach-checking it twice. (A world a
  // file `extends` is taken as unchanged while the process runs.)
  const std::optional<WorldKey> key = world_key(model_file, world_file, check);
  if (key) {
    std::lock_guard lock(world_cache_mutex);
    if (auto it = world_cache.find(*key); it != world_cache.end())
      if (auto built = it->second.lock()) {
        shared_ = std::static_pointer_cast<const Shared>(built);
        start_instance();
        return;
      }
  }
  auto shared = std::make_shared<Shared>();
  shared->model = RobotModel::load(model_file);
  shared->world = WorldDescription::load(world_file);
  const RobotModel& model = shared->model;
  const WorldDescription& world = shared->world;
  const std::string where = world.file.string();
  const LinkFrame& tool = world.robot.tool;
  const Eigen::Isometry3d base(Eigen::Translation3d(world.robot.root_offset));
  shared->tool_link = model.link_index(tool.link, where + ": key 'tool.link'");
  shared->tool_chain = model.chain(tool.link, tool.offset, base);
  shared->limits = model.joint_limits();
  shared->initial.assign(model.joint_names().size(), 0.0);
  for (const auto& [joint, deg] : world.initial_deg) {
    const int i = model.joint_index(joint, where + ": key 'robot.initial_deg." + joint + "'");
    const auto [lo, hi] = shared->limits[static_cast<std::size_t>(i)];
    require(deg * kDeg >= lo - 1e-9 && deg * kDeg <= hi + 1e-9,
            fmt::format("{}: key 'robot.initial_deg.{}': expected a value within the joint's limits [{:.4g}, {:.4g}] "
                        "deg, found {}",
                        where, joint, lo / kDeg, hi / kDeg, deg));
    shared->initial[static_cast<std::size_t>(i)] = deg * kDeg;
  }

  // The parts: the tool's position, the objects, the sensor.
  shared->feature_names = {"ee_x", "ee_y", "ee_z"};
  std::map<std::string, std::string> feature_owner;
  MultibodyContact contact;
  for (const WorldObjectEntry& e : world.objects) {
    ObjectSlot slot;
    slot.entry = &e;
    const WorldObject& o = *e.object;
    const std::vector<double> init = o.initial_state();
    slot.offset = shared->initial_state.size();
    slot.size = init.size();
    shared->initial_state.insert(shared->initial_state.end(), init.begin(), init.end());
    slot.on_link = !e.link.empty();
    if (slot.on_link) {
      const int link = model.link_index(e.link, e.where + ".link");
      slot.chain = model.chain(e.link, e.pose, base);
      if (o.follows_tool())
        throw Error(fmt::format("{}: an object of type '{}' follows the tool, so it cannot be fixed to a link (it "
                                "would move with the arm): give it `xyz` in the root frame instead of `link`",
                                e.where, e.type));
      for (const ContactSurface& c : o.contact_surfaces()) contact.on_links.emplace_back(link, multibody_surface(c, e.pose));
    } else {
      slot.root_to_object = e.pose.inverse();
      const auto surfaces = o.contact_surfaces();
      if (!surfaces.empty()) {
        MultibodyContact::Body body;
        body.pose = e.pose;
        for (const ContactSurface& c : surfaces) body.surfaces.push_back(multibody_surface(c, Eigen::Isometry3d::Identity()));
        slot.contact_body = static_cast<int>(contact.bodies.size());
        contact.bodies.push_back(std::move(body));
      }
      if (o.follows_tool()) shared->followers.push_back(shared->objects.size());
    }
    slot.feature_offset = shared->feature_names.size();
    for (const std::string& f : o.feature_names()) {
      const auto [it, fresh] = feature_owner.emplace(f, e.name);
      if (!fresh || f.rfind("ee_", 0) == 0)
        throw Error(fmt::format("{}: object '{}' gives feature '{}', which {} gives already: feature names must be "
                                "unique in a world",
                                e.where, e.name, f, fresh ? "the tool" : "object '" + it->second + "'"));
      shared->feature_names.push_back(f);
    }
    slot.features = shared->feature_names.size() - slot.feature_offset;
    slot.watched = world.camera && slot.features > 0 && VirtualCamera::draws_itself(o, init);
    slot.interventions = o.interventions();
    WorldEstimate estimates;
    o.estimate(init, estimates);
    shared->gives_estimates = shared->gives_estimates || !estimates.empty();
    shared->objects.push_back(std::move(slot));
  }
  if (world.sensor) {
    contact.sensor_link = model.link_index(world.sensor->frame.link, where + ": key 'sensor.link'");
    contact.sensor_offset = world.sensor->frame.offset;
    shared->wrench_offset = shared->feature_names.size();
    for (const char* axis : {"fx", "fy", "fz", "tx", "ty", "tz"}) {
      if (feature_owner.count(axis))
        throw Error(fmt::format("{}: object '{}' gives feature '{}', which the wrist sensor gives already", where,
                                feature_owner[axis], axis));
      shared->feature_names.emplace_back(axis);
    }
  }
  check_box_pairs(world);
  shared->collisions = world_collisions(model, world, shared->objects, shared->tool_link);
  shared->contact_bodies = contact.bodies.size();
  shared->multibody = std::make_unique<Multibody>(multibody_links(model), world.robot.root_offset, contact);
  shared_ = shared;
  start_instance();
  check_start();
  if (check && world.reach) check_reach();
  if (key) {
    std::lock_guard lock(world_cache_mutex);
    std::erase_if(world_cache, [](const auto& entry) { return entry.second.expired(); });
    world_cache[*key] = shared_;
  }
}

void SimbodySimulator::start_instance() {
  q_ = shared_->initial;
  state_ = shared_->initial_state;
  simbody_->state = shared_->multibody->default_state();
  simbody_->displacements.assign(shared_->contact_bodies, Eigen::Vector3d::Zero());
  simbody_->hit = {};
  simbody_->hit_joints.assign(q_.size(), 0.0);
  simbody_->shifts.assign(shared_->objects.size(), Eigen::Vector3d::Zero());
  if (shared_->world.camera) simbody_->camera_noise = shared_->world.camera->noise_start();
}

SimbodySimulator::~SimbodySimulator() = default;

SimbodySimulator::SimbodySimulator(const SimbodySimulator& other)
    : shared_(other.shared_),
      q_(other.q_),
      state_(other.state_),
      simbody_(std::make_unique<SimbodyState>(*other.simbody_)) {}

const RobotModel& SimbodySimulator::model() const { return shared_->model; }
const WorldDescription& SimbodySimulator::world() const { return shared_->world; }
const std::vector<std::string>& SimbodySimulator::joint_names() const { return shared_->model.joint_names(); }
std::vector<std::pair<double, double>> SimbodySimulator::joint_limits() const { return shared_->limits; }
std::vector<std::string> SimbodySimulator::feature_names() const { return shared_->feature_names; }
std::unique_ptr<Simulator> SimbodySimulator::clone() const { return std::make_unique<SimbodySimulator>(*this); }

std::span<double> SimbodySimulator::state_of(std::size_t k) {
  const ObjectSlot& o = shared_->objects[k];
  return std::span<double>(state_).subspan(o.offset, o.size);
}
std::span<const double> SimbodySimulator::state_of(std::size_t k) const {
  const ObjectSlot& o = shared_->objects[k];
  return std::span<const double>(state_).subspan(o.offset, o.size);
}

std::span<const double> SimbodySimulator::object_state(const std::string& name) const {
  std::string names;
  for (std::size_t k = 0; k < shared_->objects.size(); ++k) {
    if (shared_->objects[k].entry->name == name) return state_of(k);
    names += (names.empty() ? "" : ", ") + shared_->objects[k].entry->name;
  }
  throw Error(fmt::format("world {} has no object named '{}'; its objects: {}", shared_->world.file.string(), name,
                          names.empty() ? "none" : names));
}

bool SimbodySimulator::copy_state_from(const Simulator& other) {
  const auto* o = dynamic_cast<const SimbodySimulator*>(&other);
  if (o == nullptr || o->shared_ != shared_) return false;  // another model or world
  if (o == this) return true;
  q_ = o->q_;
  std::copy(o->state_.begin(), o->state_.end(), state_.begin());  // same size: no allocation
  // The Simbody state is realized again from q_ and the object states when
  // asked (as after sync()): copying a SimTK::State would allocate.
  simbody_->valid = false;
  simbody_->hit = o->simbody_->hit;
  if (simbody_->hit) std::copy(o->simbody_->hit_joints.begin(), o->simbody_->hit_joints.end(), simbody_->hit_joints.begin());
  // The noise too: a frame depends on the state copied, not on this
  // instance's earlier frames.
  if (shared_->world.camera && shared_->world.camera->noisy()) simbody_->camera_noise = o->simbody_->camera_noise;
  return true;
}

void SimbodySimulator::check_reach() const {
  const WorldDescription& w = shared_->world;
  const ReachCheck& r = *w.reach;
  const std::string where = w.file.string();
  require(!shared_->followers.empty(),
          where + ": table 'reach': no object of the world follows the tool, so there is nothing to reach; drop the "
                  "table or add an object that follows the tool (e.g. a paintable_surface)");
  std::vector<int> idx;
  for (std::size_t k = 0; k < r.joints.size(); ++k) {
    const int i = shared_->model.joint_index(r.joints[k], where + ": key 'reach.joints'");
    const auto [lo, hi] = shared_->limits[static_cast<std::size_t>(i)];
    require(r.lower_deg[k] * kDeg >= lo - 1e-9 && r.upper_deg[k] * kDeg <= hi + 1e-9,
            fmt::format("{}: key 'reach': joint '{}' range [{}, {}] deg (the gene bounds mapped to the joint) lies "
                        "outside the joint's limits [{:.4g}, {:.4g}] deg in {}",
                        where, r.joints[k], r.lower_deg[k], r.upper_deg[k], lo / kDeg, hi / kDeg,
                        shared_->model.file().string()));
    idx.push_back(i);
  }
  require(!idx.empty(), where + ": key 'reach.joints': expected at least one joint, found none");
  // Sweep the last joint across its range at every grid point of the others,
  // letting the objects follow the tool as a move would: what no sweep
  // touches cannot be reached.
  std::vector<double> swept = shared_->initial_state;
  const int n = static_cast<int>(idx.size());
  std::vector<int> steps(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    steps[k] = std::max(1, static_cast<int>(std::ceil((r.upper_deg[k] - r.lower_deg[k]) / r.step_deg)));
  std::vector<int> counter(static_cast<std::size_t>(n - 1), 0);
  std::vector<double> from = shared_->initial, to = shared_->initial;
  const int sweep_steps = steps[n - 1];
  while (true) {
    for (int k = 0; k < n - 1; ++k)
      from[idx[k]] = to[idx[k]] = (r.lower_deg[k] + (r.upper_deg[k] - r.lower_deg[k]) * counter[k] / steps[k]) * kDeg;
    from[idx[n - 1]] = r.lower_deg[n - 1] * kDeg;
    to[idx[n - 1]] = r.upper_deg[n - 1] * kDeg;
    const KinematicChain::Sweep sweep = shared_->tool_chain.sweep(from, to);
    Eigen::Vector3d prev = sweep.position(0);
    for (int s = 1; s <= sweep_steps; ++s) {
      const Eigen::Vector3d p = sweep.position(static_cast<double>(s) / sweep_steps);
      for (std::size_t f : shared_->followers) {
        const ObjectSlot& o = shared_->objects[f];
        o.entry->object->tool_moved(o.root_to_object * prev, o.root_to_object * p,
                                    std::span<double>(swept).subspan(o.offset, o.size));
      }
      prev = p;
    }
    int k = 0;
    for (; k < n - 1; ++k) {
      if (++counter[k] <= steps[k]) break;
      counter[k] = 0;
    }
    if (k == n - 1) break;
  }
  for (std::size_t f : shared_->followers) {
    const ObjectSlot& o = shared_->objects[f];
    const std::string missing = o.entry->object->unreached(std::span<const double>(swept).subspan(o.offset, o.size));
    if (missing.empty()) continue;
    throw Error(fmt::format("{}: object '{}' ({}): {}, with joints {} inside the 'reach' ranges. Move the object (its "
                            "key 'xyz', {}) or the tool.",
                            where, o.entry->name, o.entry->type, missing, joined(r.joints), o.entry->where));
  }
}

void SimbodySimulator::reset() {
  q_ = shared_->initial;
  std::copy(shared_->initial_state.begin(), shared_->initial_state.end(), state_.begin());
  simbody_->valid = false;
  simbody_->hit = {};
  if (shared_->world.camera && shared_->world.camera->noisy())
    simbody_->camera_noise = shared_->world.camera->noise_start();
}

void SimbodySimulator::sync(const SensorData& perceived) {
  // Checks of every candidate's path: the message is made only on failure.
  if (perceived.joint_names.size() != perceived.joint_positions.size())
    throw Error(fmt::format("simbody sync: {} joint names but {} joint positions", perceived.joint_names.size(),
                            perceived.joint_positions.size()));
  const auto& names = shared_->model.joint_names();
  for (std::size_t k = 0; k < perceived.joint_names.size(); ++k) {
    const auto it = std::find(names.begin(), names.end(), perceived.joint_names[k]);
    if (it == names.end()) continue;  // a joint of the robot this model leaves out
    const double v = perceived.joint_positions[k];
    if (!std::isfinite(v))
      throw Error(fmt::format("simbody sync: joint '{}' perceived at {}, expected a finite angle [rad]",
                              perceived.joint_names[k], v));
    const auto i = static_cast<std::size_t>(it - names.begin());
    q_[i] = std::clamp(v, shared_->limits[i].first, shared_->limits[i].second);
  }
  if (!perceived.world.empty())
    for (std::size_t k = 0; k < shared_->objects.size(); ++k)
      shared_->objects[k].entry->object->sync(perceived.world, state_of(k));
  simbody_->valid = false;
  simbody_->hit = {};
}

void SimbodySimulator::move(std::span<const double> target_in) {
  const auto& names = shared_->model.joint_names();
  if (target_in.size() != names.size())
    throw Error(fmt::format("simbody move: expected {} joint targets ({}), found {}", names.size(), joined(names),
                            target_in.size()));
  // Local copy (no allocation after the first call would need a member; a
  // small vector here is cheap next to the path).
  thread_local std::vector<double> target;
  target.assign(target_in.begin(), target_in.end());
  double largest = 0;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (!std::isfinite(target[i]))
      throw Error(
          fmt::format("simbody move: target of joint '{}' is {}, expected a finite angle [rad]", names[i], target[i]));
    target[i] = std::clamp(target[i], shared_->limits[i].first, shared_->limits[i].second);
    largest = std::max(largest, std::abs(target[i] - q_[i]));
  }
  // The links against the world, until the first contact (which makes
  // every later move of this state infeasible too).
  if (!shared_->collisions.empty() && !simbody_->hit) {
    shifts(simbody_->shifts);
    const LinkHit hit = shared_->collisions.path(q_, target, simbody_->shifts, simbody_->scratch);
    if (hit) {
      simbody_->hit = hit;
      for (std::size_t i = 0; i < q_.size(); ++i) simbody_->hit_joints[i] = q_[i] + hit.s * (target[i] - q_[i]);
    }
  }
  if (!shared_->followers.empty()) {
    // Sub-steps of at most max_step_deg in any joint; between sub-steps the
    // tip moves on a segment, which the objects that follow it get whole.
    auto moved = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      for (std::size_t f : shared_->followers) {
        const ObjectSlot& o = shared_->objects[f];
        o.entry->object->tool_moved(o.root_to_object * a, o.root_to_object * b, state_of(f));
      }
    };
    const int steps = std::max(1, static_cast<int>(std::ceil(largest / (shared_->world.max_step_deg * kDeg))));
    const KinematicChain::Sweep sweep = shared_->tool_chain.sweep(q_, target);
    Eigen::Vector3d prev = sweep.position(0);
    if (largest == 0) moved(prev, prev);
    for (int s = 1; s <= steps && largest > 0; ++s) {
      const Eigen::Vector3d p = sweep.position(static_cast<double>(s) / steps);
      moved(prev, p);
      prev = p;
    }
  }
  std::copy(target.begin(), target.end(), q_.begin());
  simbody_->valid = false;
}

Eigen::Vector3d SimbodySimulator::tool_position() const { return shared_->tool_chain.position(q_); }
Eigen::Isometry3d SimbodySimulator::tool_pose() const { return shared_->tool_chain.pose(q_); }

void SimbodySimulator::realize_contact() const {
  if (simbody_->valid) return;
  for (std::size_t k = 0; k < shared_->objects.size(); ++k) {
    const ObjectSlot& o = shared_->objects[k];
    if (o.contact_body >= 0)
      simbody_->displacements[static_cast<std::size_t>(o.contact_body)] = o.entry->object->displacement(state_of(k));
  }
  shared_->multibody->realize(simbody_->state, q_, simbody_->displacements);
  simbody_->wrench = shared_->multibody->sensor_wrench(simbody_->state);
  // The sensor is not tared: it also reads what it carries out of contact.
  if (const auto& sensor = shared_->world.sensor)
    for (int k = 0; k < 3; ++k) simbody_->wrench[static_cast<std::size_t>(k)] += sensor->force_offset[k];
  simbody_->valid = true;
}

Wrench SimbodySimulator::wrench() const {
  if (!shared_->world.sensor) return Wrench{};
  realize_contact();
  return simbody_->wrench;
}

Eigen::Vector3d SimbodySimulator::simbody_tool_position() const {
  realize_contact();
  return shared_->multibody->link_pose(simbody_->state, shared_->tool_link) *
         shared_->world.robot.tool.offset.translation();
}

void SimbodySimulator::features(std::span<double> out) const {
  if (out.size() != shared_->feature_names.size())
    throw Error(fmt::format("simbody features: expected room for {} values, found {}", shared_->feature_names.size(),
                            out.size()));
  const Eigen::Vector3d p = tool_position();
  out[0] = p.x();
  out[1] = p.y();
  out[2] = p.z();
  for (std::size_t k = 0; k < shared_->objects.size(); ++k) {
    const ObjectSlot& o = shared_->objects[k];
    if (o.features > 0) o.entry->object->features(state_of(k), out.subspan(o.feature_offset, o.features));
  }
  if (shared_->world.sensor) {
    const Wrench w = wrench();
    std::copy(w.begin(), w.end(), out.begin() + static_cast<std::ptrdiff_t>(shared_->wrench_offset));
  }
}

// A frame that does not show all of a watched object would be misread (a box
// before the wall counts as painted cells), so it is refused.
void SimbodySimulator::check_sights(const std::vector<Sight>& sights) const {
  const VirtualCamera& camera = *shared_->world.camera;
  for (const Sight& s : sights) {
    const WorldObjectEntry& seen = *shared_->objects[s.object].entry;
    const std::string where = seen.where + ": ";
    const std::string what = fmt::format("the camera cannot see all of object '{}', whose features it reads", seen.name);
    if (s.pixels == 0)
      throw Error(fmt::format("{}{}: it is out of view (none of it in the {} x {} frame); aim [camera] look_at_xyz "
                              "at it",
                              where, what, camera.width(), camera.height()));
    if (!s.hidden_by.empty()) {
      std::string list;
      for (const auto& [nearer, count] : s.hidden_by)
        list += fmt::format("{}'{}' ({} of its {} pixels)", list.empty() ? "" : ", ",
                            shared_->objects[nearer].entry->name, count, s.pixels);
      throw Error(fmt::format("{}{}: it is behind object {}, which the camera would read as part of it", where, what,
                              list));
    }
    if (s.on_border > 0)
      throw Error(fmt::format("{}{}: it is partly out of view ({} of its {} pixels on the edge of the {} x {} frame); "
                              "move [camera] position_xyz back or widen fov_deg",
                              where, what, s.on_border, s.pixels, camera.width(), camera.height()));
  }
}

void SimbodySimulator::sense(const SensorRequest& request, SensorData& d) const {
  if (d.joint_names != shared_->model.joint_names()) d.joint_names = shared_->model.joint_names();
  d.joint_positions.assign(q_.begin(), q_.end());
  if (request.wrench && shared_->world.sensor)
    d.wrench = wrench();
  else
    d.wrench.reset();
  if (request.image && shared_->world.camera) {
    std::vector<DrawnObject> drawn;
    drawn.reserve(shared_->objects.size());
    for (std::size_t k = 0; k < shared_->objects.size(); ++k) {
      const ObjectSlot& o = shared_->objects[k];
      drawn.push_back({o.entry->object.get(), o.on_link ? o.chain.pose(q_).inverse() : o.root_to_object, state_of(k),
                       o.watched});
    }
    std::vector<Sight> sights;
    d.image = shared_->world.camera->render(drawn, simbody_->camera_noise, &sights);
    check_sights(sights);
  } else {
    d.image.reset();
  }
  d.world.clear();
  if (request.world)
    for (std::size_t k = 0; k < shared_->objects.size(); ++k)
      shared_->objects[k].entry->object->estimate(state_of(k), d.world);
}

SensorRequest SimbodySimulator::provides() const {
  return {shared_->world.sensor.has_value(), shared_->world.camera.has_value(), shared_->gives_estimates};
}

void SimbodySimulator::intervene(const std::string& what, const Config& params) {
  const std::string where = params.where();
  if (what == "push_joint") {
    const std::string joint = params.get_string("joint");
    const int i = shared_->model.joint_index(joint, where + ": key 'joint'");
    const double delta = params.get_number("delta_deg", 0.0, -360, 360);
    std::vector<double> target = q_;
    target[static_cast<std::size_t>(i)] += delta * kDeg;
    params.check_all_used();
    move(target);  // the push moves the arm along a path like any move
    return;
  }
  // The objects that take it; `object` names one when several could.
  const std::string only = params.get_string("object", "");
  std::vector<std::size_t> takers;
  std::string known = "push_joint";
  for (std::size_t k = 0; k < shared_->objects.size(); ++k) {
    const ObjectSlot& o = shared_->objects[k];
    for (const std::string& i : o.interventions) {
      known += fmt::format(", {} (object '{}')", i, o.entry->name);
      if (i == what && (only.empty() || only == o.entry->name)) takers.push_back(k);
    }
  }
  if (takers.empty())
    throw Error(fmt::format("{}: unknown intervention '{}'{}: no object of world {} takes it (known: {})", where, what,
                            only.empty() ? "" : " for object '" + only + "'", shared_->world.file.string(), known));
  if (takers.size() > 1)
    params.fail("object", fmt::format("intervention '{}' is taken by several objects: name one with `object = \"...\"` "
                                      "(known: {})",
                                      what, known));
  // A copy of the object's state, so that an error in the parameters leaves
  // the world as it was.
  const std::size_t k = takers.front();
  const std::span<double> state = state_of(k);
  thread_local std::vector<double> next;
  next.assign(state.begin(), state.end());
  shared_->objects[k].entry->object->intervene(what, params, next);
  params.check_all_used();
  std::copy(next.begin(), next.end(), state.begin());
  simbody_->valid = false;
}

}  // namespace cgda::sim
