// fake_ros2_control: a ros2_control robot on the DDS wire for the
// end-to-end test (FakeRos2Control in a process of its own). It runs until
// SIGTERM/SIGINT or --duration, logs every endpoint it discovers and, at
// exit, what it did:
//   fake_ros2_control --joints a,b,c [--initial-deg 0,10,-5] [--extra x,y] [--wrench-topic /ft] [--duration S]
// The domain: CGDA_DOMAIN, else ROS_DOMAIN_ID, else 0.
#include <csignal>
#include <iostream>
#include <mutex>
#include <numbers>
#include <thread>

#include <CLI/CLI.hpp>

#include "fake_ros2_control.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A fake ros2_control robot (joint_trajectory_controller + joint_state_broadcaster) for tests"};
  cgda::ros2::test::FakeOptions o;
  double duration_s = 60;
  app.add_option("--joints", o.joints, "the joints the controller drives")->delimiter(',')->required();
  std::vector<double> initial_deg;
  app.add_option("--initial-deg", initial_deg, "start pose [deg], one per --joints joint (default: zeros)")
      ->delimiter(',');
  app.add_option("--extra", o.extra_joints, "joints published but never driven")->delimiter(',');
  app.add_option("--wrench-topic", o.wrench_topic, "publish a WrenchStamped here (ROS 2 name)");
  app.add_option("--malformed", o.malformed, "send malformed joint states: counts or nan")
      ->check(CLI::IsMember({"counts", "nan"}));
  app.add_option("--malformed-after", o.malformed_after, "... once this many trajectories were followed");
  app.add_option("--rate", o.rate_hz, "joint states a second")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--duration", duration_s, "stop after this many seconds")->check(CLI::Range(0.1, 3600.0));
  CLI11_PARSE(app, argc, argv);
  if (!initial_deg.empty() && initial_deg.size() != o.joints.size()) {
    std::cerr << "fake_ros2_control: --initial-deg: expected " << o.joints.size() << " angles, found "
              << initial_deg.size() << "\n";
    return 2;
  }
  for (double d : initial_deg) o.initial.push_back(d * std::numbers::pi / 180.0);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  std::mutex out;
  o.on_endpoint = [&out](const cgda::dds::DiscoveredEndpoint& e) {
    if (!e.alive) return;
    std::lock_guard lock(out);
    std::cout << "endpoint " << (e.kind == cgda::dds::DiscoveredEndpoint::Kind::writer ? "writer" : "reader") << " "
              << e.topic << " " << e.type << " " << (e.reliable ? "reliable" : "best_effort") << " "
              << (e.transient_local ? "transient_local" : "volatile") << std::endl;
  };
  try {
    cgda::ros2::test::FakeRos2Control robot(o);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
    while (!g_stop && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard lock(out);
    std::cout << "fake_ros2_control: " << robot.trajectories().size() << " trajectories followed, " << robot.refused()
              << " refused, " << robot.published() << " joint states published" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "fake_ros2_control: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
