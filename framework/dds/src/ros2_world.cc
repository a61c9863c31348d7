#include "ros2_world.h"

#include <algorithm>
#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::dds::world {

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// A topic key: a ROS 2 name (or "" where `optional`), checked now.
std::string topic_key(const Config& table, const char* key, const std::string& def, bool optional) {
  const std::string name = table.get_string(key, def);
  if (name.empty()) {
    if (!optional) table.fail(key, "expected a ROS 2 topic name (e.g. " + def + "), found an empty string");
    return name;
  }
  try {
    ros2::wire_topic(name);
  } catch (const Error& e) {
    table.fail(key, e.what());
  }
  return name;
}

ros2_msg::Time ros_time(const msg::Time& t) {
  ros2_msg::Time out;
  out.sec(t.sec());
  out.nanosec(t.nanosec());
  return out;
}

}  // namespace

Ros2Options Ros2Options::from_config(const Config& table, bool wrench) {
  Ros2Options o;
  o.joint_states = topic_key(table, "joint_states_topic", o.joint_states, false);
  o.trajectory = topic_key(table, "trajectory_topic", o.trajectory, false);
  o.wrench = topic_key(table, "wrench_topic", o.wrench, true);
  o.image = topic_key(table, "image_topic", o.image, true);
  if (wrench && !o.wrench.empty() && !table.has("wrench_frame"))
    table.fail("wrench_frame", fmt::format("expected the header.frame_id of the WrenchStamped on {}: the link the "
                                           "world's force/torque sensor is on (e.g. \"r_wrist_pitch_link\" for "
                                           "TEO's JR3), found none",
                                           o.wrench));
  o.wrench_frame = table.get_string("wrench_frame", o.wrench_frame);
  o.camera_frame = table.get_string("camera_frame", o.camera_frame);
  o.trajectory_lease_s = table.get_number("trajectory_lease_s", o.trajectory_lease_s, 0.0, 3600.0);
  if (o.trajectory_lease_s > 0 && o.trajectory_lease_s < 0.01)
    table.fail("trajectory_lease_s", fmt::format("expected 0 (infinite, ROS 2's default) or 0.01..3600 [s], found {}",
                                                 o.trajectory_lease_s));
  return o;
}

std::string check_trajectory(const ros2_msg::JointTrajectory& t, const std::vector<std::string>& world_joints,
                             Trajectory& out) {
  out = {};
  if (t.joint_names().empty()) return "no joint_names";
  for (std::size_t k = 0; k < t.joint_names().size(); ++k) {
    const std::string& name = t.joint_names()[k];
    const auto it = std::find(world_joints.begin(), world_joints.end(), name);
    if (it == world_joints.end())
      return fmt::format("joint '{}' is not a joint of this robot ({})", name, join(world_joints));
    const int index = static_cast<int>(it - world_joints.begin());
    if (std::find(out.joints.begin(), out.joints.end(), index) != out.joints.end())
      return fmt::format("joint '{}' is named twice", name);
    out.joints.push_back(index);
  }
  double previous = 0;
  for (std::size_t p = 0; p < t.points().size(); ++p) {
    const auto& point = t.points()[p];
    if (point.positions().size() != out.joints.size())
      return fmt::format("point {} has {} positions for {} joint_names (this controller takes positions)", p,
                         point.positions().size(), out.joints.size());
    for (std::size_t k = 0; k < point.positions().size(); ++k)
      if (!std::isfinite(point.positions()[k]))
        return fmt::format("point {}: the position of joint '{}' is not finite", p, t.joint_names()[k]);
    const auto& d = point.time_from_start();
    if (d.sec() < 0 || d.nanosec() >= 1000000000u)
      return fmt::format("point {}: time_from_start {} s {} ns is not a valid duration", p, d.sec(), d.nanosec());
    const double time_s = d.sec() + 1e-9 * d.nanosec();
    if (time_s < previous)
      return fmt::format("point {}: time_from_start {} s is before the previous point's {} s", p, time_s, previous);
    previous = time_s;
    out.points.push_back({point.positions(), time_s});
  }
  return {};
}

Ros2World::Ros2World(const Participant& participant, Ros2Options options, std::vector<std::string> joints,
                     std::vector<std::pair<double, double>> limits, bool wrench, bool image)
    : o_(std::move(options)),
      joints_(std::move(joints)),
      limits_(std::move(limits)),
      states_(participant, ros2::wire_topic(o_.joint_states), ros2::sensor_data_qos()) {
  if (wrench && !o_.wrench.empty())
    wrench_ = std::make_unique<Publisher<ros2_msg::WrenchStamped>>(participant, ros2::wire_topic(o_.wrench),
                                                               ros2::sensor_data_qos());
  if (image && !o_.image.empty())
    image_ = std::make_unique<Publisher<ros2_msg::Image>>(participant, ros2::wire_topic(o_.image), ros2::sensor_data_qos());
  Qos qos = ros2::default_qos().from_one_writer();
  qos.liveliness_lease_s = o_.trajectory_lease_s;
  trajectories_ = std::make_unique<Subscriber<ros2_msg::JointTrajectory>>(
      participant, ros2::wire_topic(o_.trajectory), qos,
      [this](const Received<ros2_msg::JointTrajectory>& sample) {
        Trajectory checked;
        const std::string refusal = check_trajectory(sample.data, joints_, checked);
        std::lock_guard lock(mutex_);
        if (!refusal.empty()) {
          ++refused_;
          // Each is said (the first few, then every 100th), even when several come within a tick.
          if (refused_ <= 5 || refused_ % 100 == 0)
            refusals_.emplace_back(refused_, fmt::format("trajectory on '{}' refused: {}", o_.trajectory, refusal));
          return;
        }
        ++accepted_;
        // A newer trajectory replaces the one being followed; one that was
        // replaced before the loop took it is still a move (ended at once),
        // so that the count is one a trajectory, whatever the loop's timing.
        if (fresh_ && fresh_writer_ == sample.writer && !fresh_->points.empty() && !fresh_->same_path(checked))
          ++superseded_;
        fresh_ = std::move(checked);
        fresh_writer_ = sample.writer;
      });
}

std::string Ros2World::describe() const {
  std::string out = fmt::format("; ROS 2: {} (all {} joints)", o_.joint_states, joints_.size());
  if (wrench_) out += ", " + o_.wrench;
  if (image_) out += ", " + o_.image;
  out += fmt::format(" (sensor-data QoS), following trajectories on {} from one controller", o_.trajectory);
  out += o_.trajectory_lease_s > 0 ? fmt::format(" (liveliness lease {} s)", o_.trajectory_lease_s)
                                   : std::string(" (no liveliness lease: ROS 2's default)");
  return out;
}

void Ros2World::load_point(const std::vector<double>& q, std::vector<double>& goal, std::vector<double>& speed,
                           double max_velocity) {
  const Trajectory::Point& point = active_.points[next_];
  const double span = point.time_s - (next_ == 0 ? 0.0 : active_.points[next_ - 1].time_s);
  for (std::size_t k = 0; k < active_.joints.size(); ++k) {
    const auto i = static_cast<std::size_t>(active_.joints[k]);
    const auto& [lo, hi] = limits_[i];
    const double target = std::clamp(point.positions[k], lo, hi);
    // Every joint arrives at time_from_start, as the controller's
    // interpolation would, unless that is faster than the world allows.
    const double timed = span > 0 ? std::abs(target - q[i]) / span : max_velocity;
    goal[i] = target;
    speed[i] = timed > 0 ? std::min(max_velocity, timed) : max_velocity;
  }
  ++next_;
}

void Ros2World::abandon() { following_ = false; }

bool Ros2World::steer(std::chrono::steady_clock::time_point now, const std::vector<double>& q,
                      std::vector<double>& goal, std::vector<double>& speed, double max_velocity,
                      std::ostream& log) {
  const auto controller = trajectories_->pinned_writer();
  std::optional<Trajectory> fresh;
  int superseded = 0;
  {
    std::lock_guard lock(mutex_);
    superseded = std::exchange(superseded_, 0);
    for (const auto& [n, why] : refusals_) log << fmt::format("[cgda-world] warning: {} ({} refused so far)\n", why, n);
    refusals_.clear();
    fresh.swap(fresh_);
    if (fresh && fresh_writer_ != controller) fresh.reset();
  }
  if (fresh) {
    // A newer trajectory ends the one before, unless it is the same path
    // again while the arm is not at its end (the ros2 plugin
    // resends it when the arm stopped short, e.g. after a hold): then the
    // move goes on, counted once. The same path once the arm is at its end
    // is the host's next move (a retry that chose the same target), though
    // the world may still be letting the last one rest.
    bool at_end = !active_.points.empty();
    for (std::size_t k = 0; at_end && k < active_.joints.size(); ++k) {
      const auto i = static_cast<std::size_t>(active_.joints[k]);
      const auto& [lo, hi] = limits_[i];
      at_end = q[i] == std::clamp(active_.points.back().positions[k], lo, hi);
    }
    const bool resent = in_progress_ && !at_end && fresh->same_path(active_);
    if (in_progress_ && !resent) ++ended_;
    ended_ += superseded;
    active_ = std::move(*fresh);
    next_ = 0;
    if (active_.points.empty()) {
      // An empty trajectory stops the arm where it is.
      for (int i : active_.joints) goal[static_cast<std::size_t>(i)] = q[static_cast<std::size_t>(i)];
      following_ = false;
      in_progress_ = false;
      return true;
    }
    in_progress_ = true;
    finished_ = false;
    following_ = true;
    load_point(q, goal, speed, max_velocity);
    return true;
  }
  if (!following_) return false;
  for (int i : active_.joints)
    if (q[static_cast<std::size_t>(i)] != goal[static_cast<std::size_t>(i)]) return false;  // on the way
  if (next_ < active_.points.size()) {
    load_point(q, goal, speed, max_velocity);
    return false;
  }
  following_ = false;
  finished_ = true;
  finished_at_ = now;
  return false;
}

int Ros2World::motor_executions(std::chrono::steady_clock::time_point now, bool at_goal, double rest_s) {
  if (in_progress_ && finished_ && at_goal &&
      std::chrono::duration<double>(now - finished_at_).count() >= rest_s) {
    ++ended_;
    in_progress_ = false;
  }
  return ended_;
}

void Ros2World::publish_joint_states(const msg::Time& stamp, const std::vector<double>& q,
                                     const std::vector<double>& v) {
  ros2_msg::JointState s;
  s.header().stamp(ros_time(stamp));
  s.name(joints_);
  s.position(q);
  s.velocity(v);
  states_.write(s);
}

void Ros2World::publish_wrench(const msg::Wrench& w) {
  if (!wrench_) return;
  ros2_msg::WrenchStamped out;
  out.header().stamp(ros_time(w.stamp()));
  out.header().frame_id(o_.wrench_frame);
  out.wrench().force().x(w.fx());
  out.wrench().force().y(w.fy());
  out.wrench().force().z(w.fz());
  out.wrench().torque().x(w.tx());
  out.wrench().torque().y(w.ty());
  out.wrench().torque().z(w.tz());
  wrench_->write(out);
}

void Ros2World::publish_image(const msg::Image& image) {
  if (!image_) return;
  frame_.header().stamp(ros_time(image.stamp()));
  frame_.header().frame_id(o_.camera_frame);
  frame_.height(image.height());
  frame_.width(image.width());
  frame_.encoding("rgb8");
  frame_.is_bigendian(0);
  frame_.step(image.width() * 3);
  frame_.data(image.data());
  image_->write(frame_);
}

std::pair<long, long> Ros2World::commands() const {
  std::lock_guard lock(mutex_);
  return {accepted_, refused_};
}

}  // namespace cgda::dds::world
