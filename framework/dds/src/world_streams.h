// Private to cgda_dds: what the robot-side world (WorldServer) publishes
// each tick: every part's joint state, and the camera's image and the
// wrist's wrench where its simulator senses them and its link names their
// topics, each also on ROS 2's topics when the world plays a ROS 2 robot.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/msg/image.h"
#include "cgda/msg/joint_state.h"
#include "cgda/msg/wrench.h"
#include "cgda/simulator.h"
#include "ros2_world.h"
#include "world_options.h"

namespace cgda::dds::world {

// Samples written, for the progress and summary lines and the stats.
struct Counters {
  std::int64_t states = 0, images = 0, wrenches = 0;
  Counters& operator+=(const Counters& o) {
    states += o.states;
    images += o.images;
    wrenches += o.wrenches;
    return *this;
  }
};

class Streams {
 public:
  // What this world senses decides which streams exist.
  Streams(const Participant& participant, const WorldOptions& options, const Simulator& sim);

  bool has_image() const { return image_writer_ != nullptr; }
  bool has_wrench() const { return wrench_writer_ != nullptr; }

  // Senses and publishes the image (if `image_due`) and the wrench (if
  // there is a stream for it); nothing is sensed when neither is sent.
  // Returns when the sensing ended.
  std::chrono::steady_clock::time_point publish_sensors(const Simulator& sim, bool image_due, Ros2World* ros2,
                                                        Counters& counts);

  // Each part's joint state: positions and velocities [rad, rad/s] in the
  // simulator's joint order, the command each part last obeyed, the
  // controller it follows (by part), and why the world refuses commands
  // (empty: it takes them).
  void publish_states(const msg::Time& stamp, const std::vector<double>& q, const std::vector<double>& velocity,
                      const std::vector<unsigned long long>& command_ids,
                      const std::function<const std::string&(std::size_t part)>& controller,
                      const std::string& refusing, Ros2World* ros2, Counters& counts);

 private:
  const WorldOptions& o_;
  std::vector<std::unique_ptr<Publisher<msg::JointState>>> state_writers_;
  std::unique_ptr<Publisher<msg::Image>> image_writer_;
  std::unique_ptr<Publisher<msg::Wrench>> wrench_writer_;
  msg::Image image_;  // reused: a frame's buffer is not reallocated each time
};

}  // namespace cgda::dds::world
