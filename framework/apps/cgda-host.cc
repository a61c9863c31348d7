// cgda-host: runs one CGDA job from a config file: loads the plugins it
// names, reads (or generalizes) the action model, lets the strategy drive
// mental and motor execution, prints progress and writes the run report.
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/host.h"
#include "cgda/plugin.h"

namespace {

// Exit status: 0 ok, 1 the run failed, 2 the config (or command line) is wrong.
constexpr int kRunFailed = 1;
constexpr int kConfigError = 2;

int error(int status, const std::string& message) {
  std::cerr << "cgda-host: error: " << message << "\n";
  return status;
}

int list_plugins(const std::string& config_file) {
  std::vector<std::filesystem::path> extra;
  if (!config_file.empty()) extra = cgda::plugin_search_paths(cgda::Config::load(config_file));
  const cgda::PluginLoader loader(extra);
  std::vector<std::string> rejected;
  const auto found = loader.list(&rejected);
  for (const auto& p : found)
    std::cout << fmt::format("{:<10} {:<16} {:<8} {}\n", cgda::to_string(p.info.kind), p.name, p.version,
                             p.library.string());
  for (const auto& r : rejected) std::cerr << "cgda-host: rejected " << r << "\n";
  if (found.empty()) {
    std::string searched;
    for (const auto& p : loader.search_paths()) searched += (searched.empty() ? "" : ", ") + p.string();
    std::cerr << "cgda-host: no plugins found; searched: " << (searched.empty() ? "(no folders)" : searched) << "\n";
  }
  return 0;
}

void print_check(const std::string& config_file, const cgda::Host& host) {
  const auto& model = host.model();
  std::string names;
  for (const auto& n : model.feature_names) names += (names.empty() ? "" : ", ") + n;
  std::cout << config_file << ": ok\n";
  std::cout << fmt::format("  action     {}: {} intermediate goals x {} feature{} ({}), {}\n", host.action_name(),
                           model.n(), model.m(), model.m() == 1 ? "" : "s", names, host.model_origin());
  for (const auto& p : host.loaded())
    std::cout << fmt::format("  {:<10} {:<16} {:<8} {}  [{}]\n", cgda::to_string(p.kind), p.name, p.version,
                             p.library.string(), p.table);
  std::cout << fmt::format("  seed       {}\n", host.seed());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs a Continuous Goal-Directed Action: loads the plugins named in a config (features,\n"
      "simulator, robot, optimizer, strategy), reads the action model (or generalizes the\n"
      "demonstrations), and lets the strategy reach each intermediate goal by mental execution\n"
      "on the simulator and motor execution on the robot. Prints one progress line per motor\n"
      "execution and a summary; --report writes the run as JSON.",
      "cgda-host"};
  std::string config_file;
  bool check = false;
  bool list = false;
  bool quiet = false;
  std::vector<std::string> overrides;
  std::uint64_t seed = 0;
  std::string report_file;
  app.add_option("--config", config_file, "The run config (TOML), e.g. configs/paint.toml");
  app.add_flag("--check", check,
               "Load the config, construct every plugin and check the model against the features and\n"
               "every key; print what was loaded and exit (0 when all is well)");
  app.add_flag("--list-plugins", list,
               "List the plugins found (kind, name, version, library); rejected libraries go to stderr");
  app.add_option("--set", overrides,
                 "KEY=VALUE: override or add a config key (VALUE in TOML syntax; a bare word is a string),\n"
                 "e.g. --set optimizer.population=20 --set strategy.plugin=iet; repeatable")
      ->allow_extra_args(false);
  auto* seed_option = app.add_option("--seed", seed, "Random seed (replaces run.seed)");
  app.add_option("--report", report_file, "Write the run report (JSON) to FILE, atomically");
  app.add_flag("--quiet", quiet, "No progress lines or summary (errors still go to stderr)");
  app.footer(
      "Exit status: 0 ok; 1 the run failed (e.g. the robot); 2 the config or the command line is wrong.\n"
      "Plugins are searched in the config's [plugins] paths, then CGDA_PLUGIN_PATH (':'-separated),\n"
      "then the build tree and the install prefix.\n"
      "Example: cgda-host --config configs/paint.toml --report paint.json");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return error(kConfigError, std::string(e.what()) + " (run with --help for usage)");
  }

  try {
    if (list) return list_plugins(config_file);
  } catch (const std::exception& e) {
    return error(kConfigError, e.what());
  }
  if (config_file.empty()) return error(kConfigError, "--config FILE is required (or use --list-plugins)");

  cgda::HostOptions options;
  options.overrides = overrides;
  if (*seed_option) options.seed = seed;
  if (!quiet && !check) options.progress = &std::cout;

  // Everything up to a constructed host is the config's business (exit 2).
  std::optional<cgda::Host> host;
  try {
    host.emplace(cgda::Host::from_config(config_file, options));
  } catch (const cgda::Error& e) {
    return error(kConfigError, e.what());
  } catch (const std::exception& e) {
    return error(kConfigError, fmt::format("{}: {}", config_file, e.what()));
  } catch (...) {
    return error(kConfigError, fmt::format("{}: unknown failure while loading", config_file));
  }
  if (!quiet)
    for (const auto& w : host->warnings()) std::cerr << "cgda-host: warning: " << w << "\n";
  if (check) {
    print_check(config_file, *host);
    return 0;
  }

  try {
    const cgda::RunReport report = host->run();
    if (!report_file.empty()) {
      cgda::write_report(report, report_file);
      if (!quiet) std::cout << "report: " << report_file << "\n";
    }
  } catch (const std::exception& e) {
    return error(kRunFailed, e.what());
  } catch (...) {
    return error(kRunFailed, "the run failed with an unknown exception");
  }
  return 0;
}
