// A DDS peer process for the multi-process tests: publishes or receives
// msg::JointState samples on one topic with the framework's default
// (localhost-only) participant, or acts as a robot's controller that sends
// one msg::JointCommand and then only stays alive (the liveliness tests
// kill it). Exit code 0 when the exchange happened.
//   cgda_dds_peer publish TOPIC --domain D [--duration S] [--qos command|sensor|latched]
//   cgda_dds_peer receive TOPIC --domain D [--count N] [--duration S] [--qos ...]
//   cgda_dds_peer command TOPIC --domain D --joint J --position RAD --max-velocity RAD_S [--duration S]
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"

int main(int argc, char** argv) {
  CLI::App app{"DDS test peer"};
  std::string role;
  std::string topic;
  int domain = 0;
  long count = 5;
  double timeout_s = 10;
  std::string qos_name = "command";
  std::string joint;
  double position = 0, max_velocity = 0.5;
  app.add_option("role", role, "publish, receive or command")
      ->required()
      ->check(CLI::IsMember({"publish", "receive", "command"}));
  app.add_option("--joint", joint, "command: the joint commanded");
  app.add_option("--position", position, "command: its target [rad]");
  app.add_option("--max-velocity", max_velocity, "command: its max_velocity [rad/s]");
  app.add_option("topic", topic, "topic name")->required();
  app.add_option("--domain", domain, "domain id")->required();
  app.add_option("--count", count, "samples to receive (receive) / readers to wait for is 1 (publish)");
  app.add_option("--duration", timeout_s, "seconds before giving up");
  app.add_option("--qos", qos_name, "command, sensor or latched")->check(CLI::IsMember({"command", "sensor", "latched"}));
  CLI11_PARSE(app, argc, argv);

  using namespace std::chrono;
  const auto deadline = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(timeout_s));
  const cgda::dds::Qos qos = qos_name == "sensor"    ? cgda::dds::Qos::sensor()
                            : qos_name == "latched" ? cgda::dds::Qos::latched(10)
                                                    : cgda::dds::Qos::command();
  try {
    cgda::dds::ParticipantOptions options;
    options.domain_id = domain;
    options.name = "cgda_dds_peer_" + role;
    cgda::dds::Participant participant(options);
    if (role == "command") {
      // One command, then nothing but the participant's own liveliness
      // assertions until the deadline (or SIGKILL).
      cgda::dds::Publisher<cgda::msg::JointCommand> publisher(participant, topic, cgda::dds::Qos::command());
      if (!publisher.wait_for_matched(1, deadline - steady_clock::now())) {
        std::cerr << "peer command: no reader matched on '" << topic << "' within " << timeout_s << " s\n";
        return 1;
      }
      cgda::msg::JointCommand command;
      command.stamp(cgda::dds::now_stamp());
      command.part("rightArm");
      command.id(1);
      command.names({joint});
      command.positions({position});
      command.max_velocity(max_velocity);
      if (!publisher.write(command) || !publisher.wait_for_acknowledgments(deadline - steady_clock::now())) return 1;
      std::cout << "sent 1" << std::endl;
      std::this_thread::sleep_until(deadline);
      return 0;
    }
    if (role == "publish") {
      // Reliable: every sample reaches the matched reader; keep publishing
      // until the deadline or until the reader went away after matching.
      cgda::dds::Publisher<cgda::msg::JointState> publisher(participant, topic, qos);
      if (!publisher.wait_for_matched(1, deadline - steady_clock::now())) {
        std::cerr << "peer publish: no reader matched on '" << topic << "' within " << timeout_s << " s\n";
        return 1;
      }
      unsigned long long id = 0;
      while (steady_clock::now() < deadline && publisher.matched() > 0) {
        cgda::msg::JointState sample;
        sample.stamp(cgda::dds::now_stamp());
        sample.part("rightArm");
        sample.names({"r_shoulder_pitch"});
        sample.positions({0.25 * static_cast<double>(id)});
        sample.command_id(++id);
        publisher.write(sample);
        std::this_thread::sleep_for(milliseconds(20));
      }
      std::cout << "published " << id << '\n';
      return 0;
    }
    cgda::dds::Subscriber<cgda::msg::JointState> subscriber(participant, topic, qos);
    std::uint64_t seen = 0;
    while (seen < static_cast<std::uint64_t>(count) && steady_clock::now() < deadline) {
      seen = subscriber.wait_for_sample(seen, deadline - steady_clock::now());
    }
    std::cout << "received " << seen << '\n';
    return seen >= static_cast<std::uint64_t>(count) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "peer " << role << ": " << e.what() << '\n';
    return 2;
  }
}
