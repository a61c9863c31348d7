// A stand-in for a ros2_control robot, written with Fast DDS and the ROS 2
// messages only (what a joint_trajectory_controller plus a
// joint_state_broadcaster look like on the wire): it takes
// trajectory_msgs/JointTrajectory on rt/<trajectory topic>, follows each
// one's points in time from where the joints are (linear interpolation, as
// the controller does for positions-only points), and publishes
// sensor_msgs/JointState on rt/<joint states topic> at `rate_hz`, with
// joints of its own the driver must ignore, in an order of its own.
// Publishers use ROS 2's default QoS (reliable, keep-last 10), as those
// ROS 2 nodes do. For tests: the ros2 plugin's in-process tests and the
// fake_ros2_control program of the end-to-end run.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/subscriber.h"

namespace cgda::ros2::test {

struct FakeOptions {
  std::optional<int> domain;                // unset: CGDA_DOMAIN, else ROS_DOMAIN_ID, else 0
  std::vector<std::string> joints;          // driven by trajectories
  std::vector<double> initial;              // [rad], one per joint (empty: zeros)
  std::vector<std::string> extra_joints;    // published at 0, never driven
  std::string joint_states_topic = "/joint_states";
  std::string trajectory_topic = "/joint_trajectory_controller/joint_trajectory";
  std::string wrench_topic;                 // empty: no wrench published
  double rate_hz = 100;
  double max_speed = 10;                    // [rad/s]: a real arm's cap, above what the driver asks
  // Bad input: once `malformed_after` trajectories were accepted, every
  // joint state is malformed: "counts" (one position fewer than names) or
  // "nan" (the first driven joint at NaN). Empty: never.
  std::string malformed;
  int malformed_after = 0;
  // Called (from a DDS thread) for every remote endpoint discovered or lost.
  std::function<void(const dds::DiscoveredEndpoint&)> on_endpoint;
};

class FakeRos2Control {
 public:
  explicit FakeRos2Control(FakeOptions options);
  ~FakeRos2Control();
  FakeRos2Control(const FakeRos2Control&) = delete;
  FakeRos2Control& operator=(const FakeRos2Control&) = delete;

  std::vector<double> positions() const;  // the driven joints, FakeOptions::joints order
  std::vector<dds::ros2_msg::JointTrajectory> trajectories() const;  // every one accepted
  int refused() const;                     // trajectories refused (unknown joint, bad sizes)
  std::uint64_t published() const;         // joint states sent so far
  void set_stuck(bool stuck);              // true: accepts trajectories but never moves
  void set_publishing(bool on);            // false: the joint state stream goes quiet
  // Sends one sample as it is (bad input from the ROS 2 side).
  void publish_raw(const dds::ros2_msg::JointState& sample);
  const dds::Participant& participant() const { return participant_; }

 private:
  void on_trajectory(const dds::ros2_msg::JointTrajectory& t);
  void loop();

  FakeOptions o_;
  dds::Participant participant_;
  mutable std::mutex mutex_;
  std::vector<double> q_;
  // The trajectory followed: waypoints (start first) and their times [s].
  std::vector<std::vector<double>> way_;
  std::vector<double> way_t_;
  std::chrono::steady_clock::time_point way_start_;
  std::vector<dds::ros2_msg::JointTrajectory> accepted_;
  int refused_ = 0;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<bool> stuck_{false}, publishing_{true}, stop_{false};
  std::unique_ptr<dds::Publisher<dds::ros2_msg::JointState>> states_;
  std::unique_ptr<dds::Publisher<dds::ros2_msg::WrenchStamped>> wrench_;
  std::unique_ptr<dds::Subscriber<dds::ros2_msg::JointTrajectory>> commands_;
  std::thread thread_;
};

}  // namespace cgda::ros2::test
