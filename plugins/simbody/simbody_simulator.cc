#include "simbody_simulator.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "multibody.h"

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

// Everything immutable after construction, shared by clones (each clone has
// its own joint vector, painted cells and Simbody state).
struct SimbodySimulator::Shared {
  RobotModel model;
  WorldDescription world;
  KinematicChain tool_chain;
  int tool_link = -1;
  std::vector<double> initial;
  std::vector<std::pair<double, double>> limits;
  std::vector<std::string> feature_names;
  std::unique_ptr<Multibody> multibody;
};

struct SimbodySimulator::SimbodyState {
  Multibody::State state;
  bool valid = false;
  Wrench wrench{};
};

SimbodySimulator::SimbodySimulator(const Config& config)
    : SimbodySimulator(config.get_path("model"), config.get_path("world"), config.get_bool("check_reach", true)) {}

PluginDescription SimbodySimulator::describe() {
  return {"TEO's mental model: the URDF as a Simbody multibody system in a world file (a wall and a camera, or a "
          "board and an iron)",
          {
              {"model", "path", "", "", "the robot's URDF", true},
              {"world", "path", "", "", "the world file (`worlds/paint.toml`, `worlds/iron.toml`)", true},
              {"check_reach", "bool", "true", "",
               "at start-up, check that the tool can reach the wall over the world's [reach] box", false},
          },
          {}};
}

SimbodySimulator::SimbodySimulator(const std::filesystem::path& model_file, const std::filesystem::path& world_file,
                                   bool check)
    : simbody_(std::make_unique<SimbodyState>()) {
  auto shared = std::make_shared<Shared>();
  shared->model = RobotModel::load(model_file);
  shared->world = WorldDescription::load(world_file);
  const RobotModel& model = shared->model;
  const WorldDescription& world = shared->world;
  const std::string where = world.file.string();
  model.link_index(world.tool.link, where + ": key 'tool.link'");
  shared->tool_chain =
      model.chain(world.tool.link, world.tool.offset, Eigen::Isometry3d(Eigen::Translation3d(world.root_offset)));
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
  if (world.iron) {
    model.link_index(world.iron->sensor.link, where + ": key 'sensor.link'");
    shared->feature_names = {"ee_x", "ee_y", "ee_z", "fz"};
  } else {
    shared->feature_names = {"painted_percent", "ee_x", "ee_y", "ee_z"};
  }
  shared->tool_link = model.link_index(world.tool.link, where + ": key 'tool.link'");
  std::optional<ContactSetup> contact;
  if (world.iron) {
    const IronScene& i = *world.iron;
    contact = ContactSetup{shared->tool_link, i.sole_centre, i.sole_radius_m, i.stiffness_pa,
                           i.dissipation_s_per_m, i.friction, i.board_top_z_m,
                           model.link_index(i.sensor.link, where + ": key 'sensor.link'"), i.sensor.offset};
  }
  shared->multibody = std::make_unique<Multibody>(multibody_links(model), world.root_offset, contact);
  shared_ = shared;
  q_ = shared_->initial;
  if (world.wall) cells_ = PaintedCells(world.wall->cells());
  simbody_->state = shared_->multibody->default_state();
  if (check && world.reach) check_reach();
}

SimbodySimulator::~SimbodySimulator() = default;

SimbodySimulator::SimbodySimulator(const SimbodySimulator& other)
    : shared_(other.shared_),
      q_(other.q_),
      cells_(other.cells_),
      board_dz_(other.board_dz_),
      simbody_(std::make_unique<SimbodyState>(*other.simbody_)) {}

const RobotModel& SimbodySimulator::model() const { return shared_->model; }
const WorldDescription& SimbodySimulator::world() const { return shared_->world; }
const std::vector<std::string>& SimbodySimulator::joint_names() const { return shared_->model.joint_names(); }
std::vector<std::pair<double, double>> SimbodySimulator::joint_limits() const { return shared_->limits; }
std::vector<std::string> SimbodySimulator::feature_names() const { return shared_->feature_names; }
std::unique_ptr<Simulator> SimbodySimulator::clone() const { return std::make_unique<SimbodySimulator>(*this); }

bool SimbodySimulator::copy_state_from(const Simulator& other) {
  const auto* o = dynamic_cast<const SimbodySimulator*>(&other);
  if (o == nullptr || o->shared_ != shared_) return false;  // another model or world
  if (o == this) return true;
  q_ = o->q_;
  cells_ = o->cells_;
  board_dz_ = o->board_dz_;
  // The Simbody state is realized again from q_ and board_dz_ when asked
  // (as after sync()): copying a SimTK::State would allocate.
  simbody_->valid = false;
  return true;
}

void SimbodySimulator::check_reach() const {
  const WorldDescription& w = shared_->world;
  const ReachCheck& r = *w.reach;
  const std::string where = w.file.string();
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
  // painting as a move would: a cell that no sweep touches cannot be painted.
  PaintedCells reached(w.wall->cells());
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
      paint_segment(*w.wall, prev, p, reached);
      prev = p;
    }
    int k = 0;
    for (; k < n - 1; ++k) {
      if (++counter[k] <= steps[k]) break;
      counter[k] = 0;
    }
    if (k == n - 1) break;
  }
  if (reached.count() == reached.size()) return;
  std::string missing;
  int shown = 0;
  for (int c = 0; c < reached.size(); ++c) {
    if (reached.painted(c)) continue;
    if (shown++ < 8) {
      const Eigen::Vector3d p = w.wall->cell_centre(c);
      missing += fmt::format("{}(row {}, col {}, centre [{:.3f}, {:.3f}, {:.3f}])", missing.empty() ? "" : ", ",
                             c / w.wall->cols, c % w.wall->cols, p.x(), p.y(), p.z());
    }
  }
  throw Error(fmt::format("{}: the wall has {} of {} cells the tool cannot reach with joints {} inside the 'reach' "
                          "ranges: {}{}. Move the wall (key 'wall.centre_xyz') or the tool.",
                          where, reached.size() - reached.count(), reached.size(), joined(r.joints), missing,
                          shown > 8 ? ", ..." : ""));
}

void SimbodySimulator::reset() {
  q_ = shared_->initial;
  cells_.clear();
  board_dz_ = 0;
  simbody_->valid = false;
}

void SimbodySimulator::sync(const SensorData& perceived) {
  require(perceived.joint_names.size() == perceived.joint_positions.size(),
          fmt::format("simbody sync: {} joint names but {} joint positions", perceived.joint_names.size(),
                      perceived.joint_positions.size()));
  const auto& names = shared_->model.joint_names();
  for (std::size_t k = 0; k < perceived.joint_names.size(); ++k) {
    const auto it = std::find(names.begin(), names.end(), perceived.joint_names[k]);
    if (it == names.end()) continue;  // a joint of the robot this model leaves out
    const double v = perceived.joint_positions[k];
    require(std::isfinite(v), fmt::format("simbody sync: joint '{}' perceived at {}, expected a finite angle [rad]",
                                          perceived.joint_names[k], v));
    const auto i = static_cast<std::size_t>(it - names.begin());
    q_[i] = std::clamp(v, shared_->limits[i].first, shared_->limits[i].second);
  }
  if (const auto it = perceived.world.find("painted_cells"); it != perceived.world.end() && shared_->world.wall) {
    require(static_cast<int>(it->second.size()) == cells_.size(),
            fmt::format("simbody sync: world estimate 'painted_cells' has {} values, expected {} (one per wall cell)",
                        it->second.size(), cells_.size()));
    cells_.clear();
    for (int c = 0; c < cells_.size(); ++c)
      if (it->second[static_cast<std::size_t>(c)] > 0.5) cells_.paint(c);
  }
  if (const auto it = perceived.world.find("board_offset_m"); it != perceived.world.end() && shared_->world.iron) {
    require(it->second.size() == 1 && std::isfinite(it->second[0]),
            "simbody sync: world estimate 'board_offset_m' must hold one finite value [m]");
    board_dz_ = it->second[0];
  }
  simbody_->valid = false;
}

void SimbodySimulator::move(std::span<const double> target_in) {
  const auto& names = shared_->model.joint_names();
  require(target_in.size() == names.size(),
          fmt::format("simbody move: expected {} joint targets ({}), found {}", names.size(), joined(names),
                      target_in.size()));
  // Local copy (no allocation after the first call would need a member; a
  // small vector here is cheap next to the path).
  thread_local std::vector<double> target;
  target.assign(target_in.begin(), target_in.end());
  double largest = 0;
  for (std::size_t i = 0; i < target.size(); ++i) {
    require(std::isfinite(target[i]),
            fmt::format("simbody move: target of joint '{}' is {}, expected a finite angle [rad]", names[i], target[i]));
    target[i] = std::clamp(target[i], shared_->limits[i].first, shared_->limits[i].second);
    largest = std::max(largest, std::abs(target[i] - q_[i]));
  }
  if (const auto& wall = shared_->world.wall) {
    // Sub-steps of at most max_step_deg in any joint; between sub-steps the
    // tip moves on a segment whose every crossed cell is painted.
    const int steps = std::max(1, static_cast<int>(std::ceil(largest / (shared_->world.max_step_deg * kDeg))));
    const KinematicChain::Sweep sweep = shared_->tool_chain.sweep(q_, target);
    Eigen::Vector3d prev = sweep.position(0);
    if (largest == 0) paint_segment(*wall, prev, prev, cells_);
    for (int s = 1; s <= steps && largest > 0; ++s) {
      const Eigen::Vector3d p = sweep.position(static_cast<double>(s) / steps);
      paint_segment(*wall, prev, p, cells_);
      prev = p;
    }
  }
  std::copy(target.begin(), target.end(), q_.begin());
  simbody_->valid = false;
}

Eigen::Vector3d SimbodySimulator::tool_position() const { return shared_->tool_chain.position(q_); }

void SimbodySimulator::realize_contact() const {
  if (simbody_->valid) return;
  shared_->multibody->realize(simbody_->state, q_, board_dz_);
  simbody_->wrench = shared_->multibody->hand_wrench_on_tool(simbody_->state);
  // The sensor is not tared: it also reads what it carries out of contact.
  if (const auto& iron = shared_->world.iron)
    for (int k = 0; k < 3; ++k) simbody_->wrench[static_cast<std::size_t>(k)] += iron->sensor_force_offset[k];
  simbody_->valid = true;
}

Wrench SimbodySimulator::wrench() const {
  realize_contact();
  return simbody_->wrench;
}

Eigen::Vector3d SimbodySimulator::simbody_tool_position() const {
  realize_contact();
  return shared_->multibody->link_pose(simbody_->state, shared_->tool_link) * shared_->world.tool.offset.translation();
}

void SimbodySimulator::features(std::span<double> out) const {
  require(out.size() == shared_->feature_names.size(),
          fmt::format("simbody features: expected room for {} values, found {}", shared_->feature_names.size(),
                      out.size()));
  const Eigen::Vector3d p = tool_position();
  if (shared_->world.iron) {
    out[0] = p.x();
    out[1] = p.y();
    out[2] = p.z();
    out[3] = wrench()[2];
  } else {
    out[0] = cells_.percent();
    out[1] = p.x();
    out[2] = p.y();
    out[3] = p.z();
  }
}

void SimbodySimulator::sense(const SensorRequest& request, SensorData& d) const {
  if (d.joint_names != shared_->model.joint_names()) d.joint_names = shared_->model.joint_names();
  d.joint_positions.assign(q_.begin(), q_.end());
  if (request.wrench && shared_->world.iron)
    d.wrench = wrench();
  else
    d.wrench.reset();
  if (request.image && shared_->world.camera)
    d.image = shared_->world.camera->render(*shared_->world.wall, cells_);
  else
    d.image.reset();
  d.world.clear();
  if (request.world) {
    if (shared_->world.wall) {
      auto& cells = d.world["painted_cells"];
      cells.resize(static_cast<std::size_t>(cells_.size()));
      for (int c = 0; c < cells_.size(); ++c) cells[static_cast<std::size_t>(c)] = cells_.painted(c) ? 1.0 : 0.0;
    }
    if (shared_->world.iron) d.world["board_offset_m"] = {board_dz_};
  }
}

SensorRequest SimbodySimulator::provides() const {
  return {shared_->world.iron.has_value(), shared_->world.camera.has_value(),
          shared_->world.wall.has_value() || shared_->world.iron.has_value()};
}

void SimbodySimulator::intervene(const std::string& what, const Config& params) {
  const std::string where = params.where();
  if (what == "paint_cells" || what == "clean_cells") {
    require(shared_->world.wall.has_value(), fmt::format("{}: intervention '{}' needs a wall; world {} has none",
                                                          where, what, shared_->world.file.string()));
    const std::vector<double> cells = params.get_numbers("cells");
    PaintedCells next = cells_;
    if (what == "clean_cells") next.clear();
    for (double c : cells) {
      if (!(c >= 0 && c < cells_.size() && c == std::floor(c)))
        params.fail("cells", fmt::format("expected cell indices 0..{}, found {}", cells_.size() - 1, c));
    }
    if (what == "paint_cells") {
      for (double c : cells) next.paint(static_cast<int>(c));
    } else {
      for (int c = 0; c < cells_.size(); ++c)
        if (cells_.painted(c) && std::find(cells.begin(), cells.end(), static_cast<double>(c)) == cells.end())
          next.paint(c);
    }
    cells_ = next;
  } else if (what == "move_board") {
    require(shared_->world.iron.has_value(), fmt::format("{}: intervention 'move_board' needs a board; world {} has none",
                                                          where, shared_->world.file.string()));
    for (const char* k : {"dx", "dy"})
      if (params.has(k))
        params.fail(k, "the board top is modelled as an unbounded plane, so only 'dz' (raise/lower, m) moves it");
    board_dz_ += params.get_number("dz", 0.0, -1.0, 1.0);
  } else if (what == "push_joint") {
    const std::string joint = params.get_string("joint");
    const int i = shared_->model.joint_index(joint, where + ": key 'joint'");
    const double delta = params.get_number("delta_deg", 0.0, -360, 360);
    std::vector<double> target = q_;
    target[static_cast<std::size_t>(i)] += delta * kDeg;
    move(target);  // the push moves the arm along a path like any move
  } else {
    throw Error(fmt::format("{}: unknown intervention '{}' (known: paint_cells, clean_cells, move_board, push_joint)",
                            where, what));
  }
  params.check_all_used();
  simbody_->valid = false;
}

}  // namespace cgda::sim
