// cgda-estop: engages (or releases) a robot's emergency stop over DDS
// (ROBOT/estop, msg::EmergencyStop; docs/dds.md "The robot-side contract").
// The robot side holds every joint on it and refuses commands until a
// release; after the release it still holds until a new command.
#include <chrono>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Engages a robot's emergency stop over DDS (ROBOT/estop): the robot side (cgda-world, or any\n"
      "robot side that keeps docs/dds.md's contract) stops and holds every joint and refuses\n"
      "commands until --release; after the release it holds until a new command arrives.",
      "cgda-estop"};
  cgda::cli::setup(app, "cgda-estop");
  bool release = false;
  std::string robot = "teo";
  std::string source = "cgda-estop";
  double timeout_s = 5;
  std::optional<int> domain;
  app.add_flag("--release", release, "Release the e-stop instead of engaging it");
  app.add_option("--robot", robot, "The robot's topic prefix (default: teo, topic teo/estop)");
  app.add_option("--source", source, "Who sends it, for the robot side's log (default: cgda-estop)");
  app.add_option("--timeout", timeout_s, "Seconds to wait for a robot side to read it (default: 5)")
      ->check(CLI::PositiveNumber);
  app.add_option("--domain,-d", domain, "DDS domain id (default: env CGDA_DOMAIN, else 0)")
      ->check(CLI::Range(0, cgda::dds::kMaxDomainId));
  app.footer(
      "Exit status: 0 when a reader of ROBOT/estop acknowledged it; 1 when none did within --timeout;\n"
      "2 for a bad command line. The participant is localhost-only.\n"
      "Example: cgda-estop --source operator; cgda-estop --release");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    cgda::dds::ParticipantOptions options;
    options.domain_id = domain;
    options.name = "cgda_estop";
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
