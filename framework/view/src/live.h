// A run followed as it goes (cgda-view --live): the robot's joint states
// (ROBOT/PART/state, the config's [robot] parts, or ROS 2's
// rt/joint_states), the world's drawable state
// (ROBOT/world, from cgda-world), the camera (ROBOT/CAMERA/rgb), the mind's
// chosen move (cgda/target) and the host's progress (cgda/progress), read
// over DDS, never written. A frame is the config's mental simulator synced
// to the latest joints and world state: drawn as the replay draws it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cgda/dds/participant.h"
#include "cgda/host.h"
#include "server.h"

namespace cgda::view {

class Live {
 public:
  // `host` is of the run's config (HostOptions::mind_only); its [robot]
  // table names the topics: a `teo` robot's ROBOT/PART/state and camera, or
  // a `ros2` robot's joint_states_topic and image_topic. `world_topic`: the
  // world's drawable state (default: ROBOT/world for `teo`, none for
  // `ros2`, whose worlds are real). cgda::Error for another robot.
  Live(const Host& host, const dds::ParticipantOptions& participant, const std::string& world_topic = {});
  ~Live();
  Live(const Live&) = delete;
  Live& operator=(const Live&) = delete;

  // One page's stream: the action document (with the steps so far), then
  // each new step and the latest frame, drawn at most every 15 ms; never a
  // queue of frames: a slow page gets the newest. Returns when the page is
  // gone or stop() was called.
  void stream(const Server::Send& send);
  // The newest camera image as PNG (nullopt before one arrived).
  std::optional<std::string> camera_png() const;
  void stop();
  // Frames made so far (for the log line at exit).
  long frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::view
