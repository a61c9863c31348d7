// cgda-world: the robot side of a DDS run on a machine with no robot: a
// simulator world served on the topics of the real TEO (docs/topics.md).
// The world is cgda::dds::WorldServer (cgda/dds/world_server.h); this is its
// command line, signals and exit status.
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "signal_stop.h"
#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/world_server.h"
#include "cgda/error.h"

namespace {

// Exit status: 0 ok (stopped by --duration or a signal), 1 the world
// failed while running, 2 the config or the command line is wrong.
constexpr int kRunFailed = 1;
constexpr int kConfigError = 2;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The robot side of a CGDA run over DDS, for a machine with no robot: serves a simulated\n"
      "world (the [simulator] plugin of the config, e.g. simbody) on the topics of the real TEO\n"
      "(docs/topics.md): joint states, wrench and camera images, and moves the arm toward each\n"
      "joint command at a finite joint speed, so that the world follows the whole path. Scripted\n"
      "interventions ([[interventions]]) change the world mid-run, as a person would.\n"
      "Run the host against it with a config whose [robot] plugin is \"teo\" (or \"dds_robot\"\n"
      "with the world's name). With a [robot.ros2] table it also plays a ros2_control robot on\n"
      "ROS 2's topics and types (docs/ros2.md), for the \"ros2\" robot plugin or any ROS 2 node.",
      "cgda-world"};
  cgda::cli::setup(app, "cgda-world");
  std::string config_file;
  double duration_s = 0;
  std::vector<std::string> overrides;
  app.add_option("--config,-c", config_file, "The world config (TOML), e.g. configs/paint-world.toml")->required();
  app.add_option("--duration,-t", duration_s, "Stop after S seconds (default: run until SIGINT, SIGTERM, SIGHUP or another stop signal)")
      ->check(cgda::cli::kSeconds);
  std::optional<int> domain;
  app.add_option("--domain,-d", domain, "DDS domain id (default: the config's [dds] domain, else env CGDA_DOMAIN, else 0)")
      ->check(CLI::Range(0, cgda::dds::kMaxDomainId));
  app.add_option("--set", overrides,
                 "KEY=VALUE: override or add a config key (VALUE in TOML syntax), e.g.\n"
                 "--set robot.max_velocity=3; repeatable")
      ->allow_extra_args(false);
  bool check = false;
  bool list_keys = false;
  app.add_flag("--check", check,
               "Load the config, make the world (simulator, objects, parts, interventions tried on a copy)\n"
               "and its participant, print what it serves and exit (0 when all is well)");
  app.add_flag("--list-keys", list_keys,
               "With --check: also print every config key cgda-world and its plugins asked for, present or\n"
               "not (file, key, type, default, else (required) or (optional)), tab-separated; the config\n"
               "reference (docs/config.md) is tested against it");
  app.footer(
      "Progress (rates, motor executions, interventions) goes to stderr. The DDS domain is --domain,\n"
      "else the config's [dds] domain, else CGDA_DOMAIN, else 0; the participant is localhost-only unless\n"
      "[dds] says otherwise. Exit status: 0 stopped by --duration or a signal; 1 the world failed;\n"
      "2 the config or the command line is wrong.\n"
      "Example: cgda-world --config configs/paint-world.toml &\n"
      "         cgda-host --config configs/paint-teo.toml");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;
  if (list_keys && !check) {
    std::cerr << "cgda-world: error: --list-keys goes with --check\n";
    return kConfigError;
  }
  // What was asked, also when loading stopped at an error (so far as it got).
  const auto print_keys = [list_keys] {
    if (!list_keys) return;
    for (const auto& q : cgda::Config::queries())
      std::cout << fmt::format("{}\t{}\t{}\t{}\n", q.source, q.key, q.type,
                               q.required ? "(required)" : q.default_value.value_or("(optional)"));
  };

  // SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGALRM: blocked from here,
  // before the world's DDS threads exist, and taken by a thread of its own
  // (signal_stop.h) that stops the world in order: its last line and the
  // hold are said, as on --duration. One that comes while loading stops
  // the world as soon as it runs.
  std::optional<cgda::cli::SignalStop> signals;
  if (!check) signals.emplace("cgda-world", "stopping (send it again to exit at once)");

  std::unique_ptr<cgda::dds::WorldServer> world;
  try {
    cgda::Config config = cgda::Config::load(config_file);
    config.apply_sets(overrides);
    cgda::dds::WorldServerOptions options;
    options.duration_s = duration_s;
    options.domain_id = domain;
    world = std::make_unique<cgda::dds::WorldServer>(std::move(config), options);
  } catch (const std::exception& e) {
    std::cerr << "cgda-world: error: " << e.what() << "\n";
    if (check) print_keys();
    return kConfigError;
  }
  if (check) {
    std::cout << "cgda-world: config ok: " << world->describe() << "\n";
    print_keys();
    return 0;
  }

  signals->on_stop([&world](const std::string&) { world->request_stop(); });
  std::cerr << "[cgda-world] " << world->describe() << std::endl;
  int status = 0;
  try {
    world->run();
  } catch (const std::exception& e) {
    std::cerr << "cgda-world: error: " << e.what() << "\n";
    status = kRunFailed;
  }
  signals->on_stop(nullptr);  // no stop may reach the world once it is being torn down
  return status;
}
