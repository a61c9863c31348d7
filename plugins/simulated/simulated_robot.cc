#include "simulated_robot.h"

#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/plugin.h"

namespace cgda::simulated {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> search_paths(const Config& config) {
  std::vector<fs::path> out;
  if (!config.has("plugin_paths")) return out;
  std::error_code ec;
  const fs::path dir = fs::absolute(fs::path(config.source()), ec).parent_path();
  for (const auto& p : config.get_strings("plugin_paths")) {
    const fs::path path(p);
    out.push_back(path.is_relative() ? (dir / path).lexically_normal() : path);
  }
  return out;
}

// The robot's world: a simulator plugin table, checked against that
// plugin's declarations as the host checks its own tables.
std::shared_ptr<Simulator> make_world(const Config& config) {
  const Config table = config.section("simulator");
  const PluginLoader loader(search_paths(config));
  const Config own = plugin_table(loader, PluginKind::simulator, table);
  return loader.create<Simulator>(table.get_string("plugin"), own);
}

}  // namespace

PluginDescription SimulatedRobot::describe() {
  return {"The real world as a separate simulator instance, reached only by motor execution and sensor "
          "perception, with scripted interventions",
          {
              {"simulator", "table", "", "",
               "the robot's world: a simulator plugin table (`plugin` and that plugin's keys)", true},
              {"plugin_paths", "strings", "", "",
               "extra folders to find the robot's simulator plugin in (relative to the config)", false},
              {"interventions", "tables", "", "",
               "[[robot.interventions]]: changes of the world mid-run (what, after_step or at_time_s, and the "
               "simulator's parameters), each checked at start-up on a copy of the world", false},
          },
          {}};
}

SimulatedRobot::SimulatedRobot(const Config& config)
    : SimulatedRobot(make_world(config), read_interventions(config)) {}

SimulatedRobot::SimulatedRobot(std::shared_ptr<Simulator> world, std::vector<Intervention> interventions)
    : world_(std::move(world)), interventions_(std::move(interventions)), start_(std::chrono::steady_clock::now()) {
  require(world_ != nullptr, "simulated robot: no simulator");
  // A dry run on a clone: checks the name and marks the keys as read, so
  // that a misspelt one is reported before the run starts.
  for (const auto& iv : interventions_) {
    const auto probe = world_->clone();
    try {
      probe->intervene(iv.what, iv.params);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: intervention \"{}\": {}", iv.where, iv.what, e.what()));
    }
  }
}

void SimulatedRobot::apply(Intervention& iv, const std::string& when) {
  world_->intervene(iv.what, iv.params);
  iv.done = true;
  std::cerr << fmt::format("[simulated] intervention \"{}\" {} ({})\n", iv.what, when, iv.where);
}

void SimulatedRobot::apply_due_by_time() {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  for (auto& iv : interventions_)
    if (!iv.done && iv.at_time_s && elapsed >= *iv.at_time_s)
      apply(iv, fmt::format("at {:.3f} s (due at {} s)", elapsed, *iv.at_time_s));
}

void SimulatedRobot::execute(std::span<const double> target, std::uint32_t move) {
  const auto& names = world_->joint_names();
  require(target.size() == names.size(),
          fmt::format("simulated robot: expected {} joint targets, found {}", names.size(), target.size()));
  for (std::size_t i = 0; i < target.size(); ++i)
    require(std::isfinite(target[i]), fmt::format("simulated robot: target of joint '{}' is not finite", names[i]));
  require(!held_.load(), "simulated robot: motor execution stopped: the robot was told to hold; nothing was moved");
  apply_due_by_time();
  world_->move(target);
  ++steps_;
  // after_step = k: after the host's move k; a move without a number (0)
  // is numbered by this robot's own count.
  const int number = move > 0 ? static_cast<int>(move) : steps_;
  for (auto& iv : interventions_)
    if (!iv.done && iv.after_step && *iv.after_step == number)
      apply(iv, fmt::format("after motor execution {}", number));
}

SensorData SimulatedRobot::perceive() {
  apply_due_by_time();
  return world_->sense_sensors();
}

}  // namespace cgda::simulated
