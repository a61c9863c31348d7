// cgda-host: runs one CGDA job from a config file: loads the plugins it
// names, reads (or generalizes) the action model, lets the strategy drive
// mental and motor execution, prints progress and writes the run report.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/chrono.h>
#include <fmt/format.h>

#include "cli.h"
#include "signal_stop.h"
#include "timings.h"
#include "cgda/atomic_file.h"
#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/run_publisher.h"
#include "cgda/error.h"
#include "cgda/input_file.h"
#include "cgda/host.h"
#include "cgda/host_text.h"
#include "cgda/plugin.h"

namespace {

// Exit status: 0 ok, 1 the run failed, 2 the config (or command line) is
// wrong, 128 + N stopped by signal N (130 SIGINT, 143 SIGTERM).
constexpr int kRunFailed = 1;
constexpr int kConfigError = cgda::cli::kUsageError;

int error(int status, const std::string& message) {
  std::cerr << "cgda-host: error: " << message << "\n";
  return status;
}

cgda::PluginLoader loader_for(const std::string& config_file) {
  std::vector<std::filesystem::path> extra;
  if (!config_file.empty()) extra = cgda::plugin_search_paths(cgda::Config::load(config_file));
  return cgda::PluginLoader(extra);
}

int list_plugins(const std::string& config_file) {
  const cgda::PluginLoader loader = loader_for(config_file);
  std::vector<std::string> rejected;
  const auto found = loader.list(&rejected);
  std::cout << cgda::plugin_list_text(found);
  for (const auto& r : rejected) std::cerr << "cgda-host: rejected " << r << "\n";
  if (found.empty()) {
    std::string searched;
    for (const auto& p : loader.search_paths()) searched += (searched.empty() ? "" : ", ") + p.string();
    std::cerr << "cgda-host: no plugins found; searched: " << (searched.empty() ? "(no folders)" : searched) << "\n";
  }
  return 0;
}

int describe_plugin(const std::string& config_file, const std::string& name, bool markdown) {
  const cgda::PluginLoader loader = loader_for(config_file);
  std::vector<std::string> rejected;
  const auto found = loader.list(&rejected);
  int shown = 0;
  for (const auto& p : found) {
    if (p.name != name) continue;
    if (shown++) std::cout << "\n";
    std::cout << (markdown ? cgda::describe_markdown(p) : cgda::describe_text(p));
  }
  if (shown) return 0;
  for (const auto& r : rejected)
    if (r.find("libcgda_plugin_" + name + ".so:") != std::string::npos)
      return error(kConfigError, fmt::format("--describe {}: rejected {}", name, r));
  std::string names;
  for (const auto& p : found) names += (names.empty() ? "" : ", ") + p.name;
  return error(kConfigError, fmt::format("--describe {}: no plugin named '{}'; plugins found: {}", name, name,
                                         names.empty() ? "none" : names));
}

}  // namespace

int main(int argc, char** argv) {
  cgda::cli::Timings timings;
  CLI::App app{
      "Runs a Continuous Goal-Directed Action: loads the plugins named in a config (features,\n"
      "simulator, robot, optimizer, strategy), reads the action model (or generalizes the\n"
      "demonstrations), and lets the strategy reach each intermediate goal by mental execution\n"
      "on the simulator and motor execution on the robot. Prints one progress line per motor\n"
      "execution and a summary; --report writes the run as JSON.",
      "cgda-host"};
  cgda::cli::setup(app, "cgda-host");
  std::string config_file;
  bool check = false;
  bool list = false;
  bool quiet = false;
  std::vector<std::string> overrides;
  std::uint64_t seed = 0;
  std::string report_file;
  app.add_option("--config,-c", config_file, "The run config (TOML), e.g. configs/paint.toml");
  app.add_flag("--check", check,
               "Load the config, construct every plugin and check the model against the features and\n"
               "every key; print what was loaded and exit (0 when all is well)");
  app.add_flag("--list-plugins", list,
               "List the plugins found (kind, name, version, library, summary); rejected libraries go to stderr");
  std::string describe;
  app.add_option("--describe", describe,
                 "Print plugin PLUGIN's kind, name, version, library, summary, the feature names it gives and\n"
                 "the table of its config keys (type, default, unit, meaning), without making it");
  bool markdown = false;
  app.add_flag("--markdown", markdown, "With --describe: the keys as a Markdown table (as docs/config.md has them)");
  app.add_option("--set", overrides,
                 "KEY=VALUE: override or add a config key (VALUE in TOML syntax; a bare word is a string),\n"
                 "e.g. --set optimizer.population=20 --set strategy.plugin=iet; repeatable")
      ->allow_extra_args(false);
  auto* seed_option = app.add_option("--seed", seed, "Random seed (replaces run.seed)");
  app.add_option("--report", report_file,
                 "Write the run report (JSON) to FILE, atomically; also when the run is stopped (SIGINT,\n"
                 "SIGTERM) or fails after it started, then marked \"complete\": false. FILE's folder is\n"
                 "checked before anything runs");
  std::string log_file;
  app.add_option("--log", log_file,
                 "Append one JSON line per motor execution to FILE as it happens, each on disk before the\n"
                 "next move (JSON Lines, docs/cli.md): a crash loses at most the step in progress");
  app.add_flag("--quiet,-q", quiet, "No progress lines or summary (errors still go to stderr)");
  app.add_flag("--timings", timings.on,
               "At exit, print on stderr where the process's time went: before main, reading the config,\n"
               "each phase of assembling the host, DDS, the run, the report, the teardown");
  bool list_keys = false;
  app.add_flag("--list-keys", list_keys,
               "With --check: also print every config key the host and the plugins asked for, present or\n"
               "not (file, key, type, default, else (required) or (optional)), tab-separated; the config\n"
               "reference is tested against it");
  bool no_dds = false;
  app.add_flag("--no-dds", no_dds,
               "Do not publish the run on DDS (by default: cgda/action_model, cgda/progress, cgda/summary\n"
               "on the localhost-only participant; [dds] table of the config)");
  std::optional<int> domain;
  app.add_option("--domain,-d", domain,
                 "DDS domain id of the run: the topics it publishes and a DDS robot's ([robot.dds])\n"
                 "(default: the config's [dds] / [robot.dds] domain, else env CGDA_DOMAIN, else 0)")
      ->check(CLI::Range(0, cgda::dds::kMaxDomainId));
  app.footer(
      "Exit status: 0 ok; 1 the run failed (e.g. the robot); 2 the config or the command line is wrong;\n"
      "130 / 143 stopped by SIGINT / SIGTERM (the robot held, the report written, marked incomplete).\n"
      "Plugins are searched in the config's [plugins] paths, then CGDA_PLUGIN_PATH (':'-separated),\n"
      "then the build tree and the install prefix.\n"
      "Example: cgda-host --config configs/paint.toml --report paint.json");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    if (list) return list_plugins(config_file);
    if (!describe.empty()) return describe_plugin(config_file, describe, markdown);
    if (markdown) return error(kConfigError, "--markdown goes with --describe");
  } catch (const std::exception& e) {
    return error(kConfigError, e.what());
  }
  if (config_file.empty())
    return error(kConfigError, "--config FILE is required (or use --list-plugins or --describe PLUGIN)");
  if (list_keys && !check) return error(kConfigError, "--list-keys goes with --check");

  // The outputs first: a run whose record cannot be written is not started.
  try {
    const std::filesystem::path inputs[] = {config_file};
    if (!report_file.empty()) {
      cgda::check_not_an_input(report_file, inputs, "the run report");
      cgda::check_writable(report_file, "the run report");
    }
    if (!log_file.empty()) {
      cgda::check_not_an_input(log_file, inputs, "the step log");
      cgda::check_writable(log_file, "the step log");
    }
    if (!report_file.empty() && !log_file.empty()) {
      std::error_code ec;
      if (std::filesystem::absolute(report_file, ec).lexically_normal() ==
          std::filesystem::absolute(log_file, ec).lexically_normal())
        return error(kConfigError, fmt::format("--report and --log name the same file '{}'", report_file));
    }
  } catch (const std::exception& e) {
    return error(kConfigError, e.what());
  }
  // SIGINT and SIGTERM: blocked from here, before any thread (the plugins',
  // DDS's) is made, and taken by a thread of their own (signal_stop.h). One
  // that comes while loading stops the run before it starts.
  std::optional<cgda::cli::SignalStop> signals;
  if (!check) signals.emplace();
  // A closed stdout is an EPIPE on the next progress line, which stops the
  // run in order (Host), not a SIGPIPE that kills it without its record.
  std::signal(SIGPIPE, SIG_IGN);

  cgda::HostOptions options;
  options.overrides = overrides;
  if (*seed_option) options.seed = seed;
  if (!quiet && !check) options.progress = &std::cout;

  // Everything up to a constructed host is the config's business (exit 2).
  std::optional<cgda::Host> host;
  cgda::Config config;
  // --list-keys: what was asked, also when loading stopped at an error (so
  // far as it got: a robot that is not there still had its keys read).
  const auto print_keys = [] {
    for (const auto& q : cgda::Config::queries())
      std::cout << fmt::format("{}\t{}\t{}\t{}\n", q.source, q.key, q.type,
                               q.required ? "(required)" : q.default_value.value_or("(optional)"));
  };
  cgda::dds::ParticipantOptions participant_options;
  try {
    // The [dds] table is read here, on the config the host gets (the
    // overrides applied first so that --set dds.domain=N counts), so that
    // the host's check of unused keys accepts it.
    config = cgda::Config::load(config_file);
    config.apply_sets(overrides);
    options.overrides.clear();  // applied once, here: the host gets this config
    if (domain) {
      // --domain is every participant's of the run: the robot driver's too.
      ::setenv("CGDA_DOMAIN", std::to_string(*domain).c_str(), 1);
      if (config.has("robot.dds.domain")) config.set("robot.dds.domain", std::to_string(*domain));
    }
    participant_options = cgda::dds::run_participant_options(config, "cgda_host");
    if (domain) participant_options.domain_id = domain;
    timings.mark("command line and config read");
    host.emplace(cgda::Host::from_config(config, options));
    timings.add(host->timings(), "host: ");
  } catch (const cgda::Error& e) {
    if (list_keys) print_keys();
    return error(kConfigError, e.what());
  } catch (const std::exception& e) {
    if (list_keys) print_keys();
    return error(kConfigError, fmt::format("{}: {}", config_file, e.what()));
  } catch (...) {
    return error(kConfigError, fmt::format("{}: unknown failure while loading", config_file));
  }
  // Every file the host read (the config and what it extends, the action
  // model or demonstrations, the world, the URDF, a limits table): neither
  // output may be one of them, --check included.
  try {
    const auto read = cgda::inputs_read();
    if (!report_file.empty()) cgda::check_not_an_input(report_file, read, "the run report");
    if (!log_file.empty()) cgda::check_not_an_input(log_file, read, "the step log");
  } catch (const cgda::Error& e) {
    return error(kConfigError, e.what());
  }
  if (!quiet)
    for (const auto& w : host->warnings()) std::cerr << "cgda-host: warning: " << w << "\n";
  if (check) {
    std::cout << cgda::check_text(config_file, *host);
    if (no_dds) {
      std::cout << "  dds        off (--no-dds)\n";
    } else {
      try {
        std::cout << fmt::format("  dds        domain {}\n", cgda::dds::resolve_domain_id(participant_options.domain_id));
      } catch (const std::exception& e) {
        return error(kConfigError, e.what());
      }
    }
    if (list_keys) print_keys();
    return 0;
  }

  // From here on the run is stopped in order: the robot holds at once, the
  // run ends at its next check, the record is written.
  signals->on_stop([&host](const std::string& reason) { host->request_stop(reason); });
  std::optional<cgda::AppendFile> log;
  std::string run_name;
  auto started = std::chrono::steady_clock::now();  // set again when the run starts
  if (!log_file.empty()) {
    try {
      log.emplace(log_file, "the step log");
    } catch (const std::exception& e) {
      signals->on_stop(nullptr);
      return error(kConfigError, e.what());
    }
    const auto now = std::chrono::system_clock::now();
    const auto seconds = std::chrono::floor<std::chrono::seconds>(now);
    run_name = fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:03d}Z pid {}", seconds,
                           std::chrono::duration_cast<std::chrono::milliseconds>(now - seconds).count(), ::getpid());
    host->observers().push_back([&log, &host, &run_name, &started](const cgda::StepRecord&) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      log->append_line(cgda::to_json_line(host->report(), run_name, host->report().steps.size(), t));
    });
  }

  std::optional<cgda::dds::RunPublisher> dds;
  if (!no_dds) {
    try {
      dds.emplace(participant_options, *host,
                  [](const std::string& w) { std::cerr << "cgda-host: warning: " << w << "\n"; });
    } catch (const std::exception& e) {
      signals->on_stop(nullptr);
      return error(kRunFailed, fmt::format("DDS progress publisher: {} (--no-dds runs without it)", e.what()));
    }
  }

  // The run, then its record whatever happened: the report (complete or
  // not), the summary on DDS, and only then the status.
  int status = 0;
  std::string failure;
  timings.mark(no_dds ? "outputs opened (no DDS)" : "outputs opened, DDS participant");
  try {
    started = std::chrono::steady_clock::now();
    host->run();
  } catch (const std::exception& e) {
    failure = e.what();
  } catch (...) {
    failure = "the run failed with an unknown exception";
  }
  // No stop may reach the host once it is being torn down.
  signals->on_stop(nullptr);
  timings.mark("the run");
  const cgda::RunReport& report = host->report();
  if (!failure.empty()) {
    status = signals->signal() != 0 && host->stop_requested() ? 128 + signals->signal() : kRunFailed;
    // Stopped because stdout was closed: the status a SIGPIPE would have
    // given, with the record kept.
    if (status == kRunFailed && host->stop_requested() && std::cout.fail()) {
      status = 128 + SIGPIPE;
      std::cerr << "cgda-host: " << failure << "; the report is kept, marked incomplete\n";
    }
    if (status == kRunFailed) error(kRunFailed, failure);
  }
  // A follower (cgda-echo) gets the summary before this process goes; a
  // silent reader is a warning unless --quiet.
  if (dds) dds->finish(report, !quiet);
  if (!report_file.empty()) {
    try {
      cgda::write_report(report, report_file);
      if (!quiet) std::cout << "report: " << report_file << (report.complete ? "" : " (incomplete)") << "\n";
    } catch (const std::exception& e) {
      error(kRunFailed, e.what());
      if (status == 0) status = kRunFailed;
    }
  }
  timings.mark("summary and report");
  // Returning (not exit()) destroys the DDS participants, the host's and
  // the robot driver's, which removes their shared-memory files.
  return status;
}
