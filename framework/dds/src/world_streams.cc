// world_streams.h: the robot-side world's sensor and joint-state streams.
#include "world_streams.h"

#include <utility>

#include "cgda/dds/qos.h"
#include "cgda/dds/stamp.h"

namespace cgda::dds::world {

Streams::Streams(const Participant& participant, const WorldOptions& options, const Simulator& sim) : o_(options) {
  const SensorData probe = sim.sense_sensors();
  if (probe.image && !o_.link.image_topic.empty())
    image_writer_ = std::make_unique<Publisher<msg::Image>>(participant, o_.link.image_topic, Qos::sensor());
  if (probe.wrench && !o_.link.wrench_topic.empty())
    wrench_writer_ = std::make_unique<Publisher<msg::Wrench>>(participant, o_.link.wrench_topic, Qos::sensor());
  for (const Part& part : o_.parts)
    state_writers_.push_back(
        std::make_unique<Publisher<msg::JointState>>(participant, part.link.state_topic, Qos::sensor()));
}

std::chrono::steady_clock::time_point Streams::publish_sensors(const Simulator& sim, bool image_due, Ros2World* ros2,
                                                               Counters& counts) {
  image_due = image_due && image_writer_;
  if (!image_due && !wrench_writer_) return std::chrono::steady_clock::now();
  SensorData sensed = sim.sense_sensors();
  const auto sensed_at = std::chrono::steady_clock::now();
  const auto stamp = now_stamp();
  if (image_due && sensed.image) {
    image_.stamp(stamp);
    image_.frame(o_.link.camera);
    image_.width(static_cast<uint32_t>(sensed.image->width));
    image_.height(static_cast<uint32_t>(sensed.image->height));
    image_.encoding("rgb8");
    image_.data(std::move(sensed.image->rgb));
    if (image_writer_->write(image_)) ++counts.images;
    if (ros2) ros2->publish_image(image_);
  }
  if (wrench_writer_ && sensed.wrench) {
    const auto& w = *sensed.wrench;
    msg::Wrench out;
    out.stamp(stamp);
    out.frame(o_.link.wrench_sensor);
    out.fx(w[0]);
    out.fy(w[1]);
    out.fz(w[2]);
    out.tx(w[3]);
    out.ty(w[4]);
    out.tz(w[5]);
    if (wrench_writer_->write(out)) ++counts.wrenches;
    if (ros2) ros2->publish_wrench(out);
  }
  return sensed_at;
}

void Streams::publish_states(const msg::Time& stamp, const std::vector<double>& q, const std::vector<double>& velocity,
                             const std::vector<unsigned long long>& command_ids,
                             const std::function<const std::string&(std::size_t part)>& controller,
                             const std::string& refusing, Ros2World* ros2, Counters& counts) {
  for (std::size_t p = 0; p < o_.parts.size(); ++p) {
    const Part& part = o_.parts[p];
    msg::JointState state;
    state.stamp(stamp);
    state.part(part.link.name);
    state.names(part.link.joints);
    std::vector<double> positions, velocities;
    for (const int i : part.index) {
      positions.push_back(q[static_cast<std::size_t>(i)]);
      velocities.push_back(velocity[static_cast<std::size_t>(i)]);
    }
    state.positions(std::move(positions));
    state.velocities(std::move(velocities));
    state.command_id(command_ids[p]);
    state.controller(controller(p));
    state.refusing(refusing);
    state_writers_[p]->write(state);
  }
  if (ros2) ros2->publish_joint_states(stamp, q, velocity);
  ++counts.states;
}

}  // namespace cgda::dds::world
