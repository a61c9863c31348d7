// cgda-probe: what the mind says at one pose, and what a contact gives at
// one depth, without running anything (docs/cli.md). --joints loads the run
// as cgda-host does (cgda::Host) and asks its mind for the action's
// features, so they are the ones every candidate is scored by; --press
// loads only the config's [simulator] and presses the world's tool straight
// into one object. The tool pose, the [reach] box and the press are the
// simbody simulator's own API (simbody_simulator.h), not the generic
// Simulator's: that is why this tool lives with the plugin.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/host.h"
#include "cgda/kinematics.h"
#include "cgda/plugin.h"
#include "cli.h"
#include "simbody_simulator.h"

namespace {

constexpr double kDeg = M_PI / 180.0;
// Exit status: 0 ok, 1 the probe failed, 2 the command line or the config is wrong.
constexpr int kFailed = 1;
constexpr int kUsage = cgda::cli::kUsageError;

int error(int status, const std::string& message) {
  std::cerr << "cgda-probe: error: " << message << "\n";
  return status;
}

std::optional<double> number(const std::string& text) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out(1);
  for (char c : text) {
    if (c == sep)
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

// "START:STOP:STEP" [m] -> the depths, or a message naming what is wrong.
std::vector<double> depth_range(const std::string& text, std::string& wrong) {
  const auto parts = split(text, ':');
  std::vector<double> v;
  for (const auto& p : parts)
    if (auto x = number(p)) v.push_back(*x);
  if (parts.size() != 3 || v.size() != 3) {
    wrong = fmt::format("expected START:STOP:STEP in metres (e.g. 0:0.05:0.005), found '{}'", cgda::cli::excerpt(text));
    return {};
  }
  if (!(v[2] > 0) || !(v[1] >= v[0])) {
    wrong = fmt::format("expected STOP >= START and STEP > 0, found '{}'", cgda::cli::excerpt(text));
    return {};
  }
  if (std::abs(v[0]) > 1 || std::abs(v[1]) > 1) {
    wrong = fmt::format("expected depths within +-1 m, found '{}'", cgda::cli::excerpt(text));
    return {};
  }
  const double count = std::floor((v[1] - v[0]) / v[2] + 1e-9) + 1;
  if (count > 10000) {
    wrong = fmt::format("expected at most 10000 depths, found {:.0f} in '{}'", count, cgda::cli::excerpt(text));
    return {};
  }
  std::vector<double> out;
  for (int i = 0; i < static_cast<int>(count); ++i) out.push_back(v[0] + i * v[2]);
  return out;
}

// The config's [simulator] as the simbody plugin's own object (its table
// checked and merged with [simulator.simbody] as the host does). The
// load-time [reach] sweep is left to the host: the probe reads the box.
cgda::sim::SimbodySimulator simbody_of(const cgda::Config& config) {
  const cgda::Config table = config.section("simulator");
  const std::string plugin = table.get_string("plugin");
  if (plugin != "simbody")
    table.fail("plugin", fmt::format("cgda-probe reads the tool, the [reach] box and contact presses of the 'simbody' "
                                     "simulator, found '{}'",
                                     plugin));
  const cgda::PluginLoader loader(cgda::plugin_search_paths(config));
  const cgda::Config own = cgda::plugin_table(loader, cgda::PluginKind::simulator, table);
  return cgda::sim::SimbodySimulator(own.get_path("model"), own.get_path("world"), false);
}

// Roll, pitch, yaw [rad] of R = Rz(yaw) Ry(pitch) Rx(roll) (as rpy_deg keys are read).
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r) {
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)),
                         std::atan2(r(1, 0), r(0, 0)));
}

std::string yes(bool b) { return b ? "yes" : "no"; }

int probe_pose(const std::string& config_file, const std::string& joints_text, bool deg, bool json) {
  std::optional<cgda::Host> host;
  std::optional<cgda::sim::SimbodySimulator> simbody;
  try {
    cgda::HostOptions options;
    options.mind_only = true;  // the mind alone: no robot link is joined
    host.emplace(cgda::Host::from_config(config_file, options));
    simbody.emplace(simbody_of(cgda::Config::load(config_file)));
  } catch (const std::exception& e) {
    return error(kUsage, e.what());
  }
  cgda::MentalExecution mind = host->mind();
  cgda::Simulator& sim = mind.simulator();
  const auto& names = sim.joint_names();
  const auto limits = sim.joint_limits();
  const cgda::GeneMap& genes = host->genes();

  // One value per gene joint (the others held as [genes] holds them), or
  // one per joint of the simulator.
  std::vector<double> given;
  for (const auto& p : split(joints_text, ',')) {
    const auto v = number(p);
    if (!v)
      return error(kUsage, fmt::format("--joints: expected comma-separated finite numbers, found '{}'",
                                       cgda::cli::excerpt(p)));
    given.push_back(*v * (deg ? kDeg : 1.0));
  }
  std::vector<double> q;
  std::string gene_joints;
  for (const auto& g : genes.genes()) gene_joints += (gene_joints.empty() ? "" : ", ") + g.joint;
  if (given.size() == static_cast<std::size_t>(genes.size())) {
    q = genes.hold();
    for (std::size_t k = 0; k < given.size(); ++k) {
      const auto it = std::find(names.begin(), names.end(), genes.genes()[k].joint);
      q[static_cast<std::size_t>(it - names.begin())] = given[k];
    }
  } else if (given.size() == names.size()) {
    q = given;
  } else {
    return error(kUsage, fmt::format("--joints: expected {} values (the gene joints {}) or {} (every joint of the "
                                     "simulator), found {}",
                                     genes.size(), gene_joints, names.size(), given.size()));
  }

  std::vector<bool> inside(q.size());
  bool all_inside = true;
  for (std::size_t i = 0; i < q.size(); ++i) {
    inside[i] = q[i] >= limits[i].first - 1e-12 && q[i] <= limits[i].second + 1e-12;
    all_inside = all_inside && inside[i];
  }
  // The mind clamps a target to the limits, as a move does.
  nlohmann::json out;
  try {
    sim.move(q);
    simbody->move(q);
    const Eigen::VectorXd& features = mind.features();
    cgda::SensorData sensed;
    sim.sense(cgda::SensorRequest{true, false, false}, sensed);
    const Eigen::Isometry3d tool = simbody->tool_pose();

    out["config"] = config_file;
    out["joints"] = nlohmann::json::array();
    for (std::size_t i = 0; i < q.size(); ++i)
      out["joints"].push_back({{"name", names[i]},
                               {"value_deg", q[i] / kDeg},
                               {"lower_deg", limits[i].first / kDeg},
                               {"upper_deg", limits[i].second / kDeg},
                               {"inside", bool(inside[i])}});
    out["inside_limits"] = all_inside;
    if (const auto& reach = simbody->world().reach) {
      nlohmann::json r = {{"inside", true}, {"joints", nlohmann::json::array()}};
      for (std::size_t k = 0; k < reach->joints.size(); ++k) {
        const auto it = std::find(names.begin(), names.end(), reach->joints[k]);
        const double v = std::clamp(q[static_cast<std::size_t>(it - names.begin())],
                                    limits[static_cast<std::size_t>(it - names.begin())].first,
                                    limits[static_cast<std::size_t>(it - names.begin())].second) /
                         kDeg;
        const bool in = v >= reach->lower_deg[k] - 1e-9 && v <= reach->upper_deg[k] + 1e-9;
        r["inside"] = r["inside"].get<bool>() && in;
        r["joints"].push_back({{"name", reach->joints[k]},
                               {"value_deg", v},
                               {"lower_deg", reach->lower_deg[k]},
                               {"upper_deg", reach->upper_deg[k]},
                               {"inside", in}});
      }
      out["reach"] = r;
    } else {
      out["reach"] = nullptr;
    }
    const Eigen::Vector3d p = tool.translation(), rpy = rpy_of(tool.linear()) / kDeg;
    out["tool"] = {{"xyz_m", {p.x(), p.y(), p.z()}}, {"rpy_deg", {rpy.x(), rpy.y(), rpy.z()}}};
    out["features"] = nlohmann::json::object();
    for (int j = 0; j < features.size(); ++j) out["features"][host->model().feature_names[static_cast<std::size_t>(j)]] = features[j];
    out["feature_order"] = host->model().feature_names;
    if (sensed.wrench)
      out["wrench"] = *sensed.wrench;
    else
      out["wrench"] = nullptr;
    // The contact alone: the reading less what the sensor reads out of
    // contact (the world's sensor.force_offset_n).
    if (const auto& sensor = simbody->world().sensor; sensor && sensed.wrench) {
      const Eigen::Vector3d offset = sensor->force_offset;
      out["sensor_offset_n"] = {offset.x(), offset.y(), offset.z()};
      out["contact_force_n"] = {(*sensed.wrench)[0] - offset.x(), (*sensed.wrench)[1] - offset.y(),
                                (*sensed.wrench)[2] - offset.z()};
    }
  } catch (const std::exception& e) {
    return error(kFailed, e.what());
  }
  if (json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format("config: {} (action '{}')\n\n", config_file, host->action_name());
  std::cout << "| joint | value [deg] | lower [deg] | upper [deg] | inside the limits |\n| --- | ---: | ---: | ---: | --- |\n";
  for (const auto& j : out["joints"])
    std::cout << fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} | {} |\n", j["name"].get<std::string>(),
                             j["value_deg"].get<double>(), j["lower_deg"].get<double>(), j["upper_deg"].get<double>(),
                             yes(j["inside"]));
  std::cout << fmt::format("\ninside the joint limits: {}{}\n", yes(all_inside),
                           all_inside ? "" : " (the mind clamps the pose to them, as every move does)");
  if (out["reach"].is_null()) {
    std::cout << "inside the reach box: the world has no [reach] table\n";
  } else {
    std::string outside;
    for (const auto& j : out["reach"]["joints"])
      if (!j["inside"].get<bool>())
        outside += fmt::format("{}{} {:.3f} not in [{}, {}] deg", outside.empty() ? "" : "; ", j["name"].get<std::string>(),
                               j["value_deg"].get<double>(), j["lower_deg"].get<double>(), j["upper_deg"].get<double>());
    std::cout << fmt::format("inside the reach box: {}{}\n", yes(out["reach"]["inside"]),
                             outside.empty() ? "" : " (" + outside + ")");
  }
  std::cout << fmt::format("tool: xyz [{:.4f}, {:.4f}, {:.4f}] m, rpy [{:.2f}, {:.2f}, {:.2f}] deg (root frame)\n\n",
                           out["tool"]["xyz_m"][0].get<double>(), out["tool"]["xyz_m"][1].get<double>(),
                           out["tool"]["xyz_m"][2].get<double>(), out["tool"]["rpy_deg"][0].get<double>(),
                           out["tool"]["rpy_deg"][1].get<double>(), out["tool"]["rpy_deg"][2].get<double>());
  std::cout << "| feature | value in the mind |\n| --- | ---: |\n";
  for (const auto& name : out["feature_order"])
    std::cout << fmt::format("| {} | {:.6g} |\n", name.get<std::string>(), out["features"][name.get<std::string>()].get<double>());
  if (out["wrench"].is_null()) {
    std::cout << "\ncontact force: the world has no wrist sensor\n";
  } else {
    const auto& w = out["wrench"];
    std::cout << fmt::format("\ncontact force (wrist sensor, root axes): fx {:.3f} fy {:.3f} fz {:.3f} N, tx {:.3f} ty "
                             "{:.3f} tz {:.3f} Nm\n",
                             w[0].get<double>(), w[1].get<double>(), w[2].get<double>(), w[3].get<double>(),
                             w[4].get<double>(), w[5].get<double>());
    const auto& c = out["contact_force_n"];
    const auto& o = out["sensor_offset_n"];
    std::cout << fmt::format("the contacts alone (less the {:.3f} {:.3f} {:.3f} N it reads out of contact): fx {:.3f} fy "
                             "{:.3f} fz {:.3f} N (the hand's push on what it holds)\n",
                             o[0].get<double>(), o[1].get<double>(), o[2].get<double>(), c[0].get<double>(),
                             c[1].get<double>(), c[2].get<double>());
  }
  return 0;
}

int probe_press(const std::string& config_file, const std::string& object, const std::string& tool,
                const std::vector<double>& depths, bool json) {
  std::optional<cgda::sim::SimbodySimulator> simbody;
  try {
    simbody.emplace(simbody_of(cgda::Config::load(config_file)));
  } catch (const std::exception& e) {
    return error(kUsage, e.what());
  }
  cgda::sim::SimbodySimulator::Press press;
  try {
    press = simbody->press(object, depths, tool);
  } catch (const cgda::Error& e) {
    return error(kUsage, fmt::format("--press {}: {}", cgda::cli::excerpt(object), e.what()));
  } catch (const std::exception& e) {
    return error(kFailed, e.what());
  }
  if (json) {
    nlohmann::json out = {{"config", config_file},
                          {"object", press.object},
                          {"type", press.type},
                          {"tool", press.tool},
                          {"tool_radius_m", press.tool_radius_m},
                          {"top_m", {press.top.x(), press.top.y(), press.top.z()}},
                          {"normal", {press.normal.x(), press.normal.y(), press.normal.z()}},
                          {"samples", nlohmann::json::array()}};
    for (const auto& s : press.samples)
      out["samples"].push_back(
          {{"depth_m", s.depth_m}, {"force_n", s.normal_n}, {"force_xyz_n", {s.force_n.x(), s.force_n.y(), s.force_n.z()}}});
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format(
      "tool '{}' (sphere, r = {:.4g} m) pressed into '{}' ({}) at [{:.4f}, {:.4f}, {:.4f}] m along -[{:.3f}, {:.3f}, "
      "{:.3f}] (root frame); force = the contact's push on the tool along the normal (> 0: out of the object)\n\n",
      press.tool, press.tool_radius_m, press.object, press.type, press.top.x(), press.top.y(), press.top.z(),
      press.normal.x(), press.normal.y(), press.normal.z());
  std::cout << "| depth [mm] | force [N] |\n| ---: | ---: |\n";
  for (const auto& s : press.samples) std::cout << fmt::format("| {:.1f} | {:.3f} |\n", s.depth_m * 1e3, s.normal_n);
  return 0;
}

// --urdf: what cgda makes of a robot model, before any config names it:
// its joints (type, parent and child, axis, limits), each chain from the
// root to a leaf link, and the links' masses. A model cgda does not take
// is the error RobotModel::load gives, in cgda's words (exit 2).
int probe_urdf(const std::string& file, bool json) {
  cgda::RobotModel model;
  try {
    model = cgda::RobotModel::load(file);
  } catch (const std::exception& e) {
    std::cerr << "cgda-probe: error: " << e.what() << "\n";
    return cgda::cli::kUsageError;
  }
  const auto& links = model.links();
  const auto& joints = model.joints();
  // A leaf: no joint has it as parent.
  std::vector<std::string> leaves;
  for (const auto& l : links)
    if (std::none_of(joints.begin(), joints.end(), [&](const cgda::ModelJoint& j) { return j.parent_link == l.name; }))
      leaves.push_back(l.name);
  // The movable joints from the root to a link, by its parent joints.
  const auto chain_to = [&](const std::string& link) {
    std::vector<std::string> out;
    for (int j = links[static_cast<std::size_t>(model.link_index(link, "--urdf"))].parent_joint; j >= 0;) {
      const cgda::ModelJoint& joint = joints[static_cast<std::size_t>(j)];
      if (joint.movable) out.insert(out.begin(), joint.name);
      j = links[static_cast<std::size_t>(model.link_index(joint.parent_link, "--urdf"))].parent_joint;
    }
    return out;
  };
  const auto type_of = [](const cgda::ModelJoint& j) {
    return !j.movable ? "fixed" : j.continuous ? "continuous" : "revolute";
  };
  if (json) {
    nlohmann::json out;
    out["urdf"] = file;
    out["root"] = links.front().name;
    for (const auto& j : joints) {
      nlohmann::json row{{"name", j.name}, {"type", type_of(j)}, {"parent", j.parent_link}, {"child", j.child_link}};
      if (j.movable) {
        row["axis"] = {j.axis.x(), j.axis.y(), j.axis.z()};
        row["lower_rad"] = j.lower;
        row["upper_rad"] = j.upper;
      }
      out["joints"].push_back(row);
    }
    for (const auto& leaf : leaves) out["chains"].push_back({{"to", leaf}, {"joints", chain_to(leaf)}});
    for (const auto& l : links) out["links"].push_back({{"name", l.name}, {"mass_kg", l.mass}});
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  const long movable = std::count_if(joints.begin(), joints.end(), [](const auto& j) { return j.movable; });
  std::cout << fmt::format("{}: {} links, {} joints ({} movable), root link '{}'\n\n", file, links.size(),
                           joints.size(), movable, links.front().name);
  std::cout << "| joint | type | parent -> child | axis | lower [deg] | upper [deg] |\n"
               "| --- | --- | --- | --- | ---: | ---: |\n";
  for (const auto& j : joints) {
    if (!j.movable) {
      std::cout << fmt::format("| {} | fixed | {} -> {} |  |  |  |\n", j.name, j.parent_link, j.child_link);
      continue;
    }
    std::cout << fmt::format("| {} | {} | {} -> {} | [{:.3g}, {:.3g}, {:.3g}] | {:.2f} | {:.2f} |\n", j.name,
                             type_of(j), j.parent_link, j.child_link, j.axis.x(), j.axis.y(), j.axis.z(),
                             j.lower / kDeg, j.upper / kDeg);
  }
  std::cout << "\nChains (the movable joints from the root to each leaf link):\n\n";
  for (const auto& leaf : leaves) {
    const auto chain = chain_to(leaf);
    std::cout << fmt::format("- {} ({} movable): {}\n", leaf, chain.size(),
                             chain.empty() ? std::string("none") : fmt::format("{}", fmt::join(chain, " -> ")));
  }
  std::cout << "\n| link | mass [kg] |\n| --- | ---: |\n";
  for (const auto& l : links)
    std::cout << fmt::format("| {} | {} |\n", l.name, l.mass > 0 ? fmt::format("{:.4g}", l.mass) : "none (no <inertial>)");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cgda-probe: the mind at one pose (the action's features, the tool, the contact force, the joint limits and the\n"
      "reach box) or the contact force against depth for the world's tool pressed straight into one object",
      "cgda-probe"};
  cgda::cli::setup(app, "cgda-probe");
  std::string config_file, joints, object, tool, depths_text = "0:0.05:0.005";
  bool deg = false, json = false;
  auto* config_option = app.add_option("--config,-c", config_file,
                                       "The run config (TOML), e.g. configs/iron.toml; --press reads only its "
                                       "[simulator]");
  std::string urdf;
  auto* urdf_option = app.add_option("--urdf", urdf,
                                     "FILE: check a robot model and print its joints (type, axis, limits), the chain "
                                     "to each\nleaf link and the links' masses, as cgda reads it (no config needed)");
  urdf_option->excludes(config_option);
  auto* joints_option = app.add_option(
      "--joints", joints,
      "J1,J2,...: one pose, one value per gene joint ([genes] order; the others held as [genes]\n"
      "holds them) or per joint of the simulator, in radians (degrees with --deg)");
  auto* deg_flag = app.add_flag("--deg", deg, "With --joints: the values are in degrees");
  auto* press_option =
      app.add_option("--press", object, "OBJECT: print force against depth for the world's tool pressed into it");
  auto* depths_option =
      app.add_option("--depths", depths_text, "With --press: START:STOP:STEP in metres (default 0:0.05:0.005)");
  auto* tool_option = app.add_option(
      "--tool", tool, "With --press: the object fixed to a link whose contact sphere presses (default: the only one)");
  app.add_flag("--json", json, "Print JSON instead of Markdown tables");
  joints_option->excludes(press_option);
  deg_flag->needs(joints_option);
  depths_option->needs(press_option);
  tool_option->needs(press_option);
  app.footer(
      "Exit status: 0 ok; 1 the probe failed; 2 the command line or the config is wrong (an unknown object,\n"
      "a bad depth range, a --joints count that fits neither the genes nor the simulator).\n"
      "Examples: cgda-probe --config configs/iron.toml --joints=-15,-23,26 --deg\n"
      "          cgda-probe --config configs/iron.toml --press board --depths 0:0.01:0.001\n"
      "          cgda-probe --urdf configs/teo/teo.urdf");
  urdf_option->excludes(joints_option)->excludes(press_option);
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;
  if (*urdf_option) return probe_urdf(urdf, json);
  if (config_file.empty()) return cgda::cli::usage_error(app, "--config is required (or --urdf FILE)");
  if (!*joints_option && !*press_option) return cgda::cli::usage_error(app, "expected --joints or --press");
  if (*joints_option) return probe_pose(config_file, joints, deg, json);
  std::string wrong;
  const std::vector<double> depths = depth_range(depths_text, wrong);
  if (!wrong.empty()) return cgda::cli::usage_error(app, "--depths: " + wrong);
  return probe_press(config_file, object, tool, depths, json);
}
