#include "geometric_imitation.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/plot.h"
#include "cgda/recognition.h"
#include "world_robot.h"

namespace cgda::gmr {
namespace fs = std::filesystem;

namespace {

Eigen::Vector2d read_range(const Config& c, const std::string& key) {
  const auto v = c.get_numbers(key);
  if (v.size() != 2 || !(v[0] < v[1]))
    c.fail(key, fmt::format("expected [low, high] with low < high, found {} numbers", v.size()));
  return {v[0], v[1]};
}

}  // namespace

std::pair<double, double> painting_window(const Demonstration& painted) {
  require(painted.values.rows() > 0 && painted.values.cols() == 1,
          fmt::format("gmr: {}: expected one field (the painted percentage)", painted.file.string()));
  const auto col = painted.values.col(0);
  const double first = col(0), top = col.maxCoeff();
  require(top > first, fmt::format("gmr: {}: the painted percentage never grows", painted.file.string()));
  Eigen::Index begin = 0, end = 0;
  while (col(begin) <= first) ++begin;
  while (col(end) < top) ++end;
  // The sample before the first increase: painting began after it.
  return {painted.time_s[static_cast<std::size_t>(std::max<Eigen::Index>(begin - 1, 0))],
          painted.time_s[static_cast<std::size_t>(end)]};
}

Alignment map_demonstrations(std::vector<Demonstration>& demos, const Mapping& mapping) {
  Alignment a;
  for (auto& d : demos) {
    require(d.values.cols() == 3,
            fmt::format("gmr: {}: expected 3 fields (x y z), found {}", d.file.string(), d.values.cols()));
    if (mapping.mirror_y) d.values.col(1) *= -1.0;
  }
  if (!mapping.align_wall) return a;
  require(mapping.painting.size() == demos.size(),
          fmt::format("gmr: {} painting windows for {} demonstrations", mapping.painting.size(), demos.size()));
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo, zlo = ylo, zhi = -ylo, xsum = 0;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const auto& d = demos[i];
    const auto [t0, t1] = mapping.painting[i];
    for (Eigen::Index r = 0; r < d.values.rows(); ++r) {
      const double t = d.time_s[static_cast<std::size_t>(r)];
      if (t < t0 || t > t1) continue;
      ylo = std::min(ylo, d.values(r, 1));
      yhi = std::max(yhi, d.values(r, 1));
      zlo = std::min(zlo, d.values(r, 2));
      zhi = std::max(zhi, d.values(r, 2));
      xsum += d.values(r, 0);
      ++a.wall_samples;
    }
  }
  require(a.wall_samples > 0 && yhi > ylo && zhi > zlo,
          fmt::format("gmr: the demonstrations' samples while painting span no area in y, z ({} samples; are the "
                      "painted-percentage recordings those of the same demonstrations, in the same order?)",
                      a.wall_samples));
  a.box_y = {ylo, yhi};
  a.box_z = {zlo, zhi};
  a.mean_x = xsum / a.wall_samples;
  a.scale = {1.0, (mapping.wall_y(1) - mapping.wall_y(0)) / (yhi - ylo),
             (mapping.wall_z(1) - mapping.wall_z(0)) / (zhi - zlo)};
  a.offset = {mapping.wall_x + mapping.depth_m - a.mean_x, mapping.wall_y(0) - a.scale(1) * ylo,
              mapping.wall_z(0) - a.scale(2) * zlo};
  for (auto& d : demos)
    for (int c = 0; c < 3; ++c) d.values.col(c) = (d.values.col(c).array() * a.scale(c) + a.offset(c)).matrix();
  return a;
}

GeometricImitation::GeometricImitation(const Config& c) {
  (void)read_termination(c);  // every strategy's keys; nothing here evolves
  k_ = c.get_int_as<int>("K", 7, 1, 100);
  t_ = c.get_int_as<int>("T", 600, 2, 100000);
  moves_ = c.get_int_as<int>("moves", 0, 0, 100000);

  const fs::path data_dir = c.has("data_dir") ? c.get_path("data_dir") : fs::path(c.source()).parent_path();
  const auto specs = c.get_strings("sources");
  if (specs.empty()) c.fail("sources", "expected at least one 'GLOB:FIELDS', found an empty list");
  for (const auto& spec : specs) {
    DemonstrationSource s;
    try {
      s = DemonstrationSource::parse(spec);
      if (s.width() != 3)
        throw Error(fmt::format("expected 3 fields (x y z), found {} in '{}'", s.width(), spec));
      if (fs::path(s.glob).is_relative()) s.glob = (data_dir / s.glob).string();
      auto demos = read_demonstrations(s);
      for (auto& d : demos) demos_.push_back(std::move(d));
    } catch (const Error& e) {
      c.fail("sources", e.what());
    }
  }

  mapping_.mirror_y = c.get_bool("mirror_y", false);
  mapping_.align_wall = c.get_choice("align", "none", {"none", "wall"}) == "wall";
  if (mapping_.align_wall) {
    mapping_.wall_x = c.get_number("wall_x_m");
    mapping_.wall_y = read_range(c, "wall_y_m");
    mapping_.wall_z = read_range(c, "wall_z_m");
    mapping_.depth_m = c.get_number("depth_m", 0.02, -1.0, 1.0);
    // Which samples were painting: the painted percentage's recordings of
    // the same demonstrations (sorted alike), on the same clock.
    const std::string spec = c.get_string("painted_source");
    try {
      DemonstrationSource s = DemonstrationSource::parse(spec);
      if (s.width() != 1)
        throw Error(fmt::format("expected 1 field (the painted percentage), found {} in '{}'", s.width(), spec));
      if (fs::path(s.glob).is_relative()) s.glob = (data_dir / s.glob).string();
      const auto painted = read_demonstrations(s);
      if (painted.size() != demos_.size())
        throw Error(fmt::format("{} recordings of the painted percentage for {} demonstrations", painted.size(),
                                demos_.size()));
      for (const auto& p : painted) mapping_.painting.push_back(painting_window(p));
    } catch (const Error& e) {
      c.fail("painted_source", e.what());
    }
  } else {
    for (const char* key : {"wall_x_m", "wall_y_m", "wall_z_m", "painted_source", "depth_m"})
      if (c.has(key)) c.fail(key, "only read with align = \"wall\"");
  }
  try {
    alignment_ = map_demonstrations(demos_, mapping_);
  } catch (const Error& e) {
    c.fail("align", e.what());
  }
  if (mapping_.align_wall)
    std::cerr << fmt::format(
        "[gmr] {} demonstrations; {} samples while painting span y {:.3f}..{:.3f}, z {:.3f}..{:.3f}, mean x {:.3f}: "
        "scaled by y {:.3f}, z {:.3f} and moved by ({:.3f}, {:.3f}, {:.3f}) m onto the wall\n",
        demos_.size(), alignment_.wall_samples, alignment_.box_y(0), alignment_.box_y(1), alignment_.box_z(0),
        alignment_.box_z(1), alignment_.mean_x, alignment_.scale(1), alignment_.scale(2), alignment_.offset(0),
        alignment_.offset(1), alignment_.offset(2));

  // The GMM over (normalised time, x, y, z): each demonstration resampled to
  // T points, so that each weighs alike whatever its duration and rate.
  Eigen::MatrixXd samples(static_cast<Eigen::Index>(demos_.size()) * t_, 4);
  for (std::size_t i = 0; i < demos_.size(); ++i)
    samples.middleRows(static_cast<Eigen::Index>(i) * t_, t_) = resample(demos_[i].time_s, demos_[i].values, t_);
  try {
    mixture_ = Mixture::fit(samples, k_);
  } catch (const Error& e) {
    c.fail("K", e.what());
  }
  std::vector<double> times;
  for (int i = 0; i < t_; ++i) times.push_back(static_cast<double>(i) / (t_ - 1));
  path_ = mixture_.regress(times);

  model_ = RobotModel::load(c.get_path("model"));
  const sim::WorldRobot world = sim::WorldRobot::load(c.get_path("world"));
  model_.link_index(world.tool.link, c.where("world"));
  chain_ = model_.chain(world.tool.link, world.tool.offset, Eigen::Isometry3d(Eigen::Translation3d(world.root_offset)));
  ik_.tolerance_m = c.get_number("ik_tolerance_m", 1e-3, 1e-9, 1.0);
  ik_.max_iterations = c.get_int_as<int>("ik_max_iterations", 100, 1, 100000);
  ik_.damping = c.get_number("ik_damping", 0.05, 0.0, 10.0);
  if (c.has("plot")) plot_ = c.get_path("plot", false);
}

PluginDescription GeometricImitation::describe() {
  std::vector<KeySpec> keys = termination_keys();
  for (auto& k : keys) k.doc += " (read by every strategy; gmr does not evolve and ignores it)";
  const std::vector<KeySpec> own = {
      {"sources", "strings", "", "",
       "demonstrations as 'GLOB:FIELDS', three fields: the end-effector x y z (e.g. 'paint/teo/leftArm/*.csv:2,3,4')",
       true},
      {"data_dir", "path", "", "", "folder the sources' globs are relative to (default: the config's folder)", false},
      {"K", "integer", "7", "", "Gaussians of the mixture over (time, x, y, z), 1 to 100 (the paper: 7 paint, 5 iron)",
       false},
      {"T", "integer", "600", "",
       "points each demonstration is resampled to and the regressed path has, 2 to 100000 (the paper: 600, 150)",
       false},
      {"moves", "integer", "0", "", "motor executions, evenly spaced along the path; 0: the action model's n goals",
       false},
      {"model", "path", "", "", "the robot's URDF (`teo/teo.urdf`), for inverse kinematics", true},
      {"world", "path", "", "", "a world file whose [tool] frame and robot.root_offset_xyz the path is a target for",
       true},
      {"mirror_y", "bool", "false", "", "y -> -y: demonstrations of the left arm for the right (sagittal plane y = 0)",
       false},
      {"align", "string", "\"none\"", "",
       "none (the demonstrations' frame is the world's) or wall (the samples while painting onto wall_*_m)", false},
      {"wall_x_m", "number", "", "m", "align = wall: the wall's plane x", false},
      {"wall_y_m", "numbers", "", "m", "align = wall: the wall's [low, high] y", false},
      {"wall_z_m", "numbers", "", "m", "align = wall: the wall's [low, high] z", false},
      {"painted_source", "string", "", "",
       "align = wall: 'GLOB:FIELD' of the painted % of the same demonstrations: when each painted (required then)",
       false},
      {"depth_m", "number", "0.02", "m", "align = wall: the painting samples' mean x lands this far behind the plane",
       false},
      {"ik_tolerance_m", "number", "0.001", "m", "IK: done this close to a path point", false},
      {"ik_max_iterations", "integer", "100", "", "IK: most damped least-squares steps per path point", false},
      {"ik_damping", "number", "0.05", "m", "IK: damping lambda of J^T (J J^T + lambda^2 I)^-1", false},
      {"plot", "path", "", "", "Plot written at the run (PNG, and SVG beside it with the extension .svg): the demonstrations, the regressed path, what IK reached, the wall",
       false},
  };
  keys.insert(keys.end(), own.begin(), own.end());
  return {"Pure geometric imitation (the paper's baseline): GMM/GMR of the demonstrated end-effector path, "
          "followed by inverse kinematics; offline, deterministic",
          keys,
          {}};
}

RunResult GeometricImitation::run(Context& context) {
  check_context(context, "gmr");
  const ActionModel& model = *context.model;
  const GeneMap& genes = *context.genes;
  const int n = model.n();
  const int moves = moves_ > 0 ? moves_ : n;

  // Start from the perceived pose; follow the path point by point.
  const Perception start = context.perceive();
  Eigen::VectorXd g = genes.from_joints(start.sensors.joint_names, start.sensors.joint_positions);
  const InverseKinematics ik(chain_, genes, model_.joint_names(), ik_);
  std::vector<Eigen::VectorXd> solved;
  std::vector<double> error;
  Eigen::MatrixXd reached(t_, 3);
  long iterations = 0;
  for (int i = 0; i < t_; ++i) {
    const IkSolution s = ik.solve(path_.row(i).transpose(), g);
    iterations += s.iterations;
    g = s.genes_deg;
    solved.push_back(g);
    error.push_back(s.error_m);
    reached.row(i) = s.reached.transpose();
  }

  // The mind's prediction of each move: the plan run in mental execution
  // from the initial state, before any motor execution (so within the
  // first planning gap, like the plan).
  std::vector<Move> plan;
  const auto mind = context.mental ? context.mental() : nullptr;
  for (int i = 0; i < moves; ++i) {
    const auto p = static_cast<std::size_t>(std::lround(static_cast<double>(i + 1) * (t_ - 1) / moves));
    Move move;
    move.goal = std::min(n - 1, static_cast<int>(static_cast<long>(i) * n / moves));
    move.joints_rad = genes.to_joints(solved[p]);
    move.evaluations = i == 0 ? iterations : 0;
    move.fitness = error[p];
    if (mind) move.predicted = mind->move(genes, solved[p]);
    plan.push_back(std::move(move));
  }
  Eigen::MatrixXd achieved(moves, model.m());
  for (int i = 0; i < moves; ++i) {
    const Move& move = plan[static_cast<std::size_t>(i)];
    const Perception perceived = context.execute(move);
    require(perceived.features.size() == model.m(),
            fmt::format("gmr: perception has {} features, the action model {}", perceived.features.size(), model.m()));
    achieved.row(i) = perceived.features.transpose();
  }
  if (plot_) write_plot(reached);  // after the moves: no part of a planning gap (RIT)
  RunResult result;
  result.evaluations = iterations;
  result.fitness = discrepancy(achieved, model.goals, context.scales, context.dtw_mode);
  return result;
}

void GeometricImitation::write_plot(const Eigen::MatrixXd& reached) const {
  std::vector<double> times;
  for (int i = 0; i < t_; ++i) times.push_back(static_cast<double>(i) / (t_ - 1));
  auto column = [](const Eigen::MatrixXd& m, int c) {
    return std::vector<double>(m.col(c).data(), m.col(c).data() + m.rows());
  };
  plot::Chart front{"front view (y, z): the path as the robot faces it", "y [m] (robot's left +)", "z [m]", {}};
  plot::Chart depth{"x (forward, into the wall for paint) over normalised time", "normalised time", "x [m]", {}};
  plot::Chart height{"z over normalised time", "normalised time", "z [m]", {}};
  const std::array<unsigned char, 3> grey{170, 170, 170};
  for (std::size_t i = 0; i < demos_.size(); ++i) {
    const Eigen::MatrixXd r = resample(demos_[i].time_s, demos_[i].values, t_);
    const std::string name = fmt::format("demonstration {}", i + 1);
    auto series = [&](std::vector<double> x, std::vector<double> y) {
      return plot::Series{name, std::move(x), std::move(y), plot::color(static_cast<int>(i) + 2), false, true};
    };
    front.series.push_back(series(column(r, 2), column(r, 3)));
    depth.series.push_back(series(column(r, 0), column(r, 1)));
    height.series.push_back(series(column(r, 0), column(r, 3)));
  }
  const std::array<unsigned char, 3> black{0, 0, 0}, red{214, 39, 40};
  front.series.push_back({fmt::format("GMR path (K = {}, T = {})", k_, t_), column(path_, 1), column(path_, 2), black,
                          false, false});
  front.series.push_back({"reached by IK", column(reached, 1), column(reached, 2), red, false, true});
  depth.series.push_back({"GMR path", times, column(path_, 0), black, false, false});
  depth.series.push_back({"reached by IK", times, column(reached, 0), red, false, true});
  height.series.push_back({"GMR path", times, column(path_, 2), black, false, false});
  height.series.push_back({"reached by IK", times, column(reached, 2), red, false, true});
  if (mapping_.align_wall) {
    const auto& y = mapping_.wall_y;
    const auto& z = mapping_.wall_z;
    front.series.push_back({"wall", {y(0), y(1), y(1), y(0), y(0)}, {z(0), z(0), z(1), z(1), z(0)}, grey, false,
                            false});
    depth.series.push_back({"wall plane", {0.0, 1.0}, {mapping_.wall_x, mapping_.wall_x}, grey, false, false});
  }
  if (plot_->has_parent_path()) fs::create_directories(plot_->parent_path());  // out/ on a fresh clone
  // The SVG to print (vector, real fonts), the PNG to preview.
  fs::path png = *plot_, svg = *plot_;
  if (plot_->extension() == ".svg")
    png.replace_extension(".png");
  else
    svg.replace_extension(".svg");
  plot::write_png({front, depth, height}, png);
  plot::write_svg({front, depth, height}, svg);
  std::cerr << fmt::format("[gmr] plot written to {} and {}\n", png.string(), svg.string());
}

}  // namespace cgda::gmr
