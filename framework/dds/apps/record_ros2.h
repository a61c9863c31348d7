// cgda-record's ROS 2 side (included by cgda-record.cc only: one translation
// unit): malformed samples left out and counted, the columns of a
// JointState topic (joints by name, or an end effector through the URDF),
// the type a topic's writer registered, and the streams of a run config
// whose [robot] is the ros2 plugin. See docs/ros2.md.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/ros2_samples.h"
#include "cgda/dds/subscriber.h"
#include "cgda/error.h"
#include "cgda/kinematics.h"
#include "cgda/sensors.h"

namespace cgda::record {

namespace dds = cgda::dds;
namespace ros2_msg = cgda::dds::ros2_msg;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// A malformed sample is left out and said on stderr (the first few, then
// every 100th): a recording never holds a NaN or a shifted column.
class Refusals {
 public:
  void add(const std::string& topic, const std::string& problem) {
    std::lock_guard lock(mutex_);
    ++count_;
    if (count_ <= 5 || count_ % 100 == 0)
      std::cerr << fmt::format("cgda-record: warning: '{}': left out {} ({} so far)\n",
                               dds::ros2::ros_topic(topic).value_or(topic), problem, count_);
  }
  long count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }

 private:
  mutable std::mutex mutex_;
  long count_ = 0;
};

// The value columns of a JointState topic: every joint of the first
// well-formed sample (later ones are read by name), or, with `chain`, the
// x y z of its tool point through the URDF's kinematics.
struct JointColumns {
  std::vector<std::string> joints;
  const cgda::RobotModel* model = nullptr;  // with chain
  std::optional<cgda::KinematicChain> chain;

  std::vector<double> values(const ros2_msg::JointState& s, std::string& names, std::string& problem) {
    problem = dds::ros2::joint_state_problem(s);
    if (!problem.empty()) return {};
    auto position = [&](const std::string& joint) -> std::optional<double> {
      const auto it = std::find(s.name().begin(), s.name().end(), joint);
      if (it == s.name().end()) return std::nullopt;
      return s.position()[static_cast<std::size_t>(it - s.name().begin())];
    };
    std::vector<double> out;
    if (chain) {
      std::vector<double> q(model->joint_names().size(), 0.0);
      for (const auto& step : chain->steps()) {
        if (step.index < 0) continue;
        const auto& joint = model->joint_names()[static_cast<std::size_t>(step.index)];
        const auto p = position(joint);
        if (!p) {
          problem = fmt::format("a JointState without joint '{}' (of the chain to the end effector)", joint);
          return {};
        }
        q[static_cast<std::size_t>(step.index)] = *p;
      }
      const Eigen::Vector3d x = chain->position(q);
      names = "ee_x ee_y ee_z";
      return {x.x(), x.y(), x.z()};
    }
    if (joints.empty()) joints = s.name();
    for (const auto& joint : joints) {
      const auto p = position(joint);
      if (!p) {
        problem = fmt::format("a JointState without joint '{}' (the columns are the first sample's joints)", joint);
        return {};
      }
      out.push_back(*p);
      names += (names.empty() ? "" : " ") + joint;
    }
    return out;
  }
};

// The type of the first writer of `wire` discovery reports.
class WriterType {
 public:
  WriterType(std::string wire, const std::atomic<bool>& stop) : wire_(std::move(wire)), stop_(stop) {}
  void on_endpoint(const dds::DiscoveredEndpoint& e) {
    if (e.kind != dds::DiscoveredEndpoint::Kind::writer || !e.alive || e.topic != wire_) return;
    std::lock_guard lock(mutex_);
    if (type_.empty()) type_ = e.type;
  }
  std::string wait(Seconds timeout) const {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    while (Clock::now() < deadline && !stop_) {
      {
        std::lock_guard lock(mutex_);
        if (!type_.empty()) return type_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::lock_guard lock(mutex_);
    return type_;
  }

 private:
  std::string wire_;
  const std::atomic<bool>& stop_;
  mutable std::mutex mutex_;
  std::string type_;
};

// The streams of a [robot] table of plugin "ros2" (as the ros2 robot plugin
// reads them): JointState merged by joint name, optional WrenchStamped and
// Image. Joints: `joints`, else the `urdf`'s movable ones, else every joint heard of.
struct Ros2Streams {
  Ros2Streams(const dds::Participant& participant, const cgda::Config& robot, Refusals& left_out)
      : refusals(left_out) {
    auto topic = [&](const char* key, const std::string& def) {
      const std::string name = robot.get_string(key, def);
      try {
        if (!name.empty() || !def.empty()) dds::ros2::wire_topic(name);
      } catch (const cgda::Error& e) {
        robot.fail(key, e.what());
      }
      return name;
    };
    states_topic = topic("joint_states_topic", "/joint_states");
    wrench_topic = topic("wrench_topic", "");
    image_topic = topic("image_topic", "");
    if (robot.has("joints"))
      joints = robot.get_strings("joints");
    else if (robot.has("urdf"))
      joints = cgda::RobotModel::load(robot.get_path("urdf")).joint_names();
    states = std::make_unique<dds::Subscriber<ros2_msg::JointState>>(
        participant, dds::ros2::wire_topic(states_topic), dds::Qos::sensor(),
        [this](const dds::Received<ros2_msg::JointState>& r) {
          std::string problem;
          std::lock_guard lock(mutex);
          if (!positions.take(r.data, problem)) refusals.add(states_topic, problem);
        });
    if (!wrench_topic.empty())
      wrench = std::make_unique<dds::Subscriber<ros2_msg::WrenchStamped>>(
          participant, dds::ros2::wire_topic(wrench_topic), dds::Qos::sensor());
    if (!image_topic.empty())
      image = std::make_unique<dds::Subscriber<ros2_msg::Image>>(participant, dds::ros2::wire_topic(image_topic),
                                                                 dds::Qos::sensor());
  }

  std::string wait(Seconds timeout) const {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    auto left = [&] { return std::max(Seconds(0), Seconds(deadline - Clock::now())); };
    if (!states->wait_for_newer(0, left())) return states_topic;
    if (wrench && !wrench->wait_for_newer(0, left())) return wrench_topic;
    if (image && !image->wait_for_newer(0, left())) return image_topic;
    return {};
  }

  // The latest data; false (said on stderr) when a stream's latest sample is malformed.
  bool fill(cgda::SensorData& data, double& time_s) const {
    {
      std::lock_guard lock(mutex);
      for (const auto& joint : joints.empty() ? positions.names() : joints) {
        const auto p = positions.position(joint);
        cgda::require(p.has_value(), fmt::format("'{}' has no position of joint '{}'", states_topic, joint));
        data.joint_names.push_back(joint);
        data.joint_positions.push_back(*p);
      }
      time_s = positions.newest_stamp_s();
    }
    std::string problem;
    if (wrench) {
      const auto w = wrench->latest();
      cgda::require(w.has_value(), fmt::format("no wrench on '{}'", wrench_topic));
      if (problem = dds::ros2::wrench_problem(w->data); !problem.empty()) return refusals.add(wrench_topic, problem), false;
      data.wrench = dds::ros2::wrench_of(w->data);
    }
    if (image) {
      const auto f = image->latest();
      cgda::require(f.has_value(), fmt::format("no image on '{}'", image_topic));
      data.image = dds::ros2::image_of(f->data, problem);
      if (!data.image) return refusals.add(image_topic, problem), false;
    }
    return true;
  }

  Refusals& refusals;
  std::string states_topic, wrench_topic, image_topic;
  std::vector<std::string> joints;
  mutable std::mutex mutex;
  dds::ros2::JointPositionsByName positions;
  std::unique_ptr<dds::Subscriber<ros2_msg::JointState>> states;  // after what it fills
  std::unique_ptr<dds::Subscriber<ros2_msg::WrenchStamped>> wrench;
  std::unique_ptr<dds::Subscriber<ros2_msg::Image>> image;
};

}  // namespace cgda::record
