#include "toy_simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::toy {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLimit = std::numbers::pi;  // both joints in [-180, 180] deg
}  // namespace

ToySimulator::ToySimulator(const Config& config) {
  cells_ = config.get_int_as<int>("cells", 10, 1, 1000);
  wall_lower_deg_ = config.get_number("wall_lower_deg", 0.0, -180, 180);
  wall_upper_deg_ = config.get_number("wall_upper_deg", 90.0, -180, 180);
  if (!(wall_lower_deg_ < wall_upper_deg_))
    config.fail("wall_upper_deg", fmt::format("expected more than wall_lower_deg = {}, found {}", wall_lower_deg_,
                                              wall_upper_deg_));
  brush_deg_ = config.get_number("brush_deg", 45.0, -180, 180);
  initial_ = {0.0, 0.0};
  if (config.has("initial_deg")) {
    const auto v = config.get_numbers("initial_deg");
    if (v.size() != 2) config.fail("initial_deg", fmt::format("expected 2 angles, found {}", v.size()));
    initial_ = {v[0] * kDeg, v[1] * kDeg};
  }
  reset();
}

PluginDescription ToySimulator::describe() {
  return {"A planar two-joint arm before a one-dimensional wall (test-only)",
          {
              {"cells", "integer", "10", "", "wall cells, 1 to 1000", false},
              {"wall_lower_deg", "number", "0", "deg", "where the wall starts along q0", false},
              {"wall_upper_deg", "number", "90", "deg", "where it ends (more than wall_lower_deg)", false},
              {"brush_deg", "number", "45", "deg", "the brush is down while q1 is at least this", false},
              {"initial_deg", "numbers", "", "deg", "the initial q0, q1 (default [0, 0])", false},
          },
          {}};
}

std::vector<std::pair<double, double>> ToySimulator::joint_limits() const {
  return {{-kLimit, kLimit}, {-kLimit, kLimit}};
}

void ToySimulator::reset() {
  joints_ = initial_;
  painted_.assign(static_cast<std::size_t>(cells_), 0.0);
  offset_deg_ = 0;
  time_s_ = 0;
  moves_ = 0;
}

void ToySimulator::sync(const SensorData& perceived) {
  for (std::size_t i = 0; i < perceived.joint_names.size() && i < perceived.joint_positions.size(); ++i)
    for (std::size_t j = 0; j < joint_names_.size(); ++j)
      if (perceived.joint_names[i] == joint_names_[j]) joints_[j] = perceived.joint_positions[i];
  if (const auto it = perceived.world.find("painted_cells"); it != perceived.world.end()) {
    require(it->second.size() == painted_.size(),
            fmt::format("toy: painted_cells: expected {} values, found {}", painted_.size(), it->second.size()));
    painted_ = it->second;
  }
  if (const auto it = perceived.world.find("wall_offset_deg"); it != perceived.world.end() && it->second.size() == 1)
    offset_deg_ = it->second[0];
  time_s_ = perceived.time_s;
}

void ToySimulator::paint_sweep(double from, double to) {
  const double lo = std::min(from, to) / kDeg - offset_deg_, hi = std::max(from, to) / kDeg - offset_deg_;
  const double width = (wall_upper_deg_ - wall_lower_deg_) / cells_;
  for (int c = 0; c < cells_; ++c) {
    const double a = wall_lower_deg_ + c * width, b = a + width;
    if (hi >= a && lo <= b) painted_[static_cast<std::size_t>(c)] = 1.0;
  }
}

void ToySimulator::move(std::span<const double> target) {
  require(target.size() == 2, fmt::format("toy: move: expected 2 joints, found {}", target.size()));
  double goal[2];
  for (int j = 0; j < 2; ++j) {
    require(!std::isnan(target[static_cast<std::size_t>(j)]), fmt::format("toy: move: joint {} is NaN", j));
    goal[j] = std::clamp(target[static_cast<std::size_t>(j)], -kLimit, kLimit);
  }
  // The brush is down on the part s in [s0, s1] of the straight path where
  // q1(s) >= brush; q0 sweeps q0(s0)..q0(s1) there.
  const double a0 = joints_[0], a1 = joints_[1], d0 = goal[0] - a0, d1 = goal[1] - a1;
  const double brush = brush_deg_ * kDeg;
  double s0 = 0, s1 = 1;
  if (d1 == 0) {
    if (a1 < brush) s0 = 2;  // never down
  } else {
    const double s = (brush - a1) / d1;  // where q1 crosses the brush angle
    if (d1 > 0) s0 = std::max(0.0, s); else s1 = std::min(1.0, s);
  }
  if (s0 <= s1) paint_sweep(a0 + s0 * d0, a0 + s1 * d0);
  time_s_ += std::hypot(d0, d1);
  joints_ = {goal[0], goal[1]};
  ++moves_;
}

void ToySimulator::features(std::span<double> out) const {
  require(out.size() == 3, fmt::format("toy: features: expected room for 3, found {}", out.size()));
  out[0] = std::cos(joints_[0]) + std::cos(joints_[0] + joints_[1]);
  out[1] = std::sin(joints_[0]) + std::sin(joints_[0] + joints_[1]);
  double painted = 0;
  for (double p : painted_) painted += p;
  out[2] = 100.0 * painted / cells_;
}

// The toy has no camera: what it senses of its wall is the wall itself, as
// world estimates, whatever the request (a simulated robot on a toy world
// perceives them so).
void ToySimulator::sense(const SensorRequest&, SensorData& s) const {
  s.time_s = time_s_;
  s.joint_names = joint_names_;
  s.joint_positions = joints_;
  s.world.clear();
  s.world["painted_cells"] = painted_;
  s.world["wall_offset_deg"] = {offset_deg_};
}

void ToySimulator::intervene(const std::string& what, const Config& params) {
  if (what == "paint_cells") {
    const auto cells = params.get_numbers("cells");
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const double c = cells[i];
      if (!(c >= 0 && c < cells_ && c == std::floor(c)))
        params.fail("cells", fmt::format("expected cell indices in [0, {}), found {} at {}", cells_, c, i));
      painted_[static_cast<std::size_t>(c)] = 1.0;
    }
  } else if (what == "push_joint") {
    const auto joint = params.get_string("joint");
    const auto it = std::find(joint_names_.begin(), joint_names_.end(), joint);
    if (it == joint_names_.end()) params.fail("joint", fmt::format("expected q0 or q1, found \"{}\"", joint));
    auto& q = joints_[static_cast<std::size_t>(it - joint_names_.begin())];
    q = std::clamp(q + params.get_number("delta_deg", 0.0, -360, 360) * kDeg, -kLimit, kLimit);
  } else if (what == "move_board") {
    offset_deg_ += params.get_number("offset_deg", 0.0, -180, 180);
  } else {
    throw Error(fmt::format("toy: unknown intervention \"{}\"; expected paint_cells, push_joint or move_board", what));
  }
}

}  // namespace cgda::toy
