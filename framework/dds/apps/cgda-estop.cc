// cgda-estop: engages (or releases) a robot's emergency stop over DDS
// (ROBOT/estop, msg::EmergencyStop; docs/dds.md "The robot-side contract").
// The robot side holds every joint on it and refuses commands until a
// release; after the release it still holds until a new command.
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "tool_participant.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"

namespace {

// The longest --timeout: an e-stop that waits longer for its robot side is
// not one; the cap also keeps the wait a finite duration.
constexpr double kMaxTimeout_s = 3600;

// The robot's name in `config_file`'s [robot] table (a world's or a run's,
// whatever its robot plugin: a dds_robot table names it), else "teo", the
// shipped worlds' (and the teo plugin's default).
std::string robot_of(const std::string& config_file) {
  if (!config_file.empty()) {
    const auto config = cgda::Config::load(config_file);
    if (const auto table = config.optional_section("robot"); table && table->has("name"))
      return table->get_string("name");
  }
  return "teo";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Engages a robot's emergency stop over DDS (ROBOT/estop): the robot side (cgda-world, or any\n"
      "robot side that keeps docs/dds.md's contract) stops and holds every joint and refuses\n"
      "commands until --release; after the release it holds until a new command arrives.",
      "cgda-estop"};
  cgda::cli::setup(app, "cgda-estop");
  bool release = false;
  std::string robot;
  std::string source = "cgda-estop";
  double timeout_s = 5;
  std::optional<int> domain;
  std::string config_file, security_dir, identity;
  app.add_flag("--release", release, "Release the e-stop instead of engaging it");
  app.add_option("--robot", robot,
                 "The robot's topic prefix (default: the --config's [robot] name, else teo: topic teo/estop)");
  app.add_option("--source", source, "Who sends it, for the robot side's log (default: cgda-estop)");
  app.add_option("--timeout", timeout_s,
                 fmt::format("Seconds to wait for a robot side to read it, finite, > 0 and at most {} (default: 5)",
                             kMaxTimeout_s))
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            double v = 0;
            try {
              v = std::stod(text);
            } catch (...) {
              return "expected a number of seconds, found '" + text + "'";
            }
            if (!std::isfinite(v) || !(v > 0) || v > kMaxTimeout_s)
              return fmt::format("expected a finite number of seconds in (0, {}], found {}", kMaxTimeout_s, text);
            return {};
          },
          "SECONDS"));
  app.add_option("--domain,-d", domain, "DDS domain id (default: the --config [dds] domain, else env CGDA_DOMAIN, else 0)")
      ->check(CLI::Range(0, cgda::dds::kMaxDomainId));
  app.add_option("--config,-c", config_file,
                 "TOML file whose [dds] table sets up the participant, [dds.security] included, and whose\n"
                 "[robot] name is the default --robot (e.g. the robot side's configs/paint-world-secure.toml)");
  cgda::dds::tools::add_security_options(app, security_dir, identity, "--config's [dds.security]",
                                         "operator, allowed to write */estop and nothing else");
  app.footer(
      "Exit status: 0 when a reader of ROBOT/estop acknowledged it; 1 when none did within --timeout;\n"
      "2 for a bad command line, config or security folder. The participant is localhost-only.\n"
      "Examples: cgda-estop --source operator; cgda-estop --release;\n"
      "  cgda-estop --security-dir certs --identity operator  (a secured robot, docs/dds.md)");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    cgda::dds::ParticipantOptions options =
        cgda::dds::tools::participant_options(config_file, domain, security_dir, identity, "operator");
    options.name = "cgda_estop";
    if (robot.empty()) robot = robot_of(config_file);
    const cgda::dds::Participant participant(options);
    const std::string topic = cgda::dds::topics::estop(robot);
    cgda::dds::Publisher<cgda::msg::EmergencyStop> writer(participant, topic, cgda::dds::Qos::estop());
    const std::chrono::duration<double> timeout(timeout_s);
    if (!writer.wait_for_matched(1, timeout)) {
      std::cerr << fmt::format("cgda-estop: nobody reads '{}' on DDS domain {} within {} s\n", topic,
                               participant.domain_id(), timeout_s);
      return 1;
    }
    cgda::msg::EmergencyStop stop;
    stop.stamp(cgda::dds::now_stamp());
    stop.engaged(!release);
    stop.source(source);
    if (!writer.write(stop) || !writer.wait_for_acknowledgments(timeout)) {
      std::cerr << fmt::format("cgda-estop: '{}' was not acknowledged within {} s\n", topic, timeout_s);
      return 1;
    }
    std::cout << fmt::format("{} {} ({} reader(s))\n", topic, release ? "released" : "engaged", writer.matched());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cgda-estop: error: " << e.what() << "\n";
    return 2;
  }
}
