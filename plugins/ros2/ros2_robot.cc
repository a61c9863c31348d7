#include "ros2_robot.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "cgda/dds/publisher.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/subscriber.h"
#include "cgda/error.h"
#include "cgda/kinematics.h"
#include "ros2_streams.h"

namespace cgda::ros2 {

namespace msg = dds::ros2_msg;
using Seconds = std::chrono::duration<double>;

namespace {

// A target this close to a limit is commanded at the limit (a gene bound
// narrowed to a limit in degrees comes back in radians a rounding off it);
// any farther out is refused.
constexpr double kLimitSlack = 1e-9;  // [rad]
// A robot that stopped short of the target once the trajectory should be
// over, and has not moved for this long, is sent the same trajectory again
// (a robot side that held when this writer's liveliness lapsed under load
// waits for a new trajectory; one merely slow keeps moving and gets none).
// cgda-world takes a trajectory with the same points as the same move.
constexpr auto kResendAfter = std::chrono::milliseconds(250);
// The longest a wait for the ROS 2 side goes without looking for a stop.
constexpr auto kStopSlice = std::chrono::milliseconds(50);

// "'/joint_states' (DDS topic rt/joint_states)": the name a ROS 2 user
// knows and the one on the wire.
std::string shown(const std::string& ros_topic) {
  return fmt::format("'{}' (DDS topic {})", ros_topic, dds::ros2::wire_topic(ros_topic));
}

void check_options(const Ros2Options& o) {
  require(!o.joints.empty(), "ros2: expected at least one joint (`joints`, or `urdf` with movable joints), found none");
  require(o.lower.size() == o.joints.size() && o.upper.size() == o.joints.size(),
          fmt::format("ros2: expected {} lower and upper limits (one per joint), found {} and {}", o.joints.size(),
                      o.lower.size(), o.upper.size()));
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < o.joints.size(); ++i) {
    require(++seen[o.joints[i]] == 1, fmt::format("ros2: joint '{}' is listed twice", o.joints[i]));
    require(std::isfinite(o.lower[i]) && std::isfinite(o.upper[i]) && o.lower[i] <= o.upper[i],
            fmt::format("ros2: joint '{}': expected finite limits with lower <= upper, found [{}, {}] rad",
                        o.joints[i], o.lower[i], o.upper[i]));
  }
  check_keys(o, "ros2");
  for (const auto* topic : {&o.joint_states_topic, &o.trajectory_topic}) dds::ros2::wire_topic(*topic);
  if (!o.wrench_topic.empty()) dds::ros2::wire_topic(o.wrench_topic);
  if (!o.image_topic.empty()) dds::ros2::wire_topic(o.image_topic);
}

}  // namespace

void Ros2Options::visit(Keys& k) {
  k("max_velocity", max_velocity, "the fastest any joint is commanded to move (sets time_from_start)",
    {.min = 1e-6, .max = 10, .unit = "rad/s"});
  k("min_duration_s", min_duration_s, "the shortest time_from_start sent", {.min = 1e-3, .max = 60, .unit = "s"});
  k("tolerance", tolerance, "|state - target| that counts as \"there\"", {.min = 1e-6, .max = 1, .unit = "rad"});
  k("settle_timeout_s", settle_timeout_s, "how long after time_from_start the joints may take to get there",
    {.min = 1e-3, .max = 3600, .unit = "s"});
  k("stale_after_s", stale_after_s, "a joint state, wrench or image stream older than this has gone quiet (an error)",
    {.min = 1e-3, .max = 3600, .unit = "s"});
  k("startup_timeout_s", startup_timeout_s, "for the ROS 2 side to show up, at the first motor execution or perception",
    {.min = 1e-3, .max = 3600, .unit = "s"});
}

PluginDescription Ros2Robot::describe() {
  const Ros2Options d;
  auto quoted = [](const std::string& s) { return fmt::format("\"{}\"", s); };
  PluginDescription out{"Any ros2_control robot over ROS 2's DDS conventions (no ROS 2 needed): JointTrajectory commands, "
          "JointState, WrenchStamped and Image streams",
          {
              {"urdf", "path", "", "", "the robot's URDF: joints (every movable one unless `joints`) and limits", false},
              {"joints", "strings", "", "",
               "the joints the controller drives, its order (default: the URDF's movable joints)", false},
              {"lower", "numbers", "", "rad", "lower joint limits, one per joint (instead of the URDF's)", false},
              {"upper", "numbers", "", "rad", "upper joint limits, one per joint (instead of the URDF's)", false},
              {"joint_states_topic", "string", quoted(d.joint_states_topic), "",
               "sensor_msgs/JointState, ROS 2 name (on the wire: rt/...)", false},
              {"trajectory_topic", "string", quoted(d.trajectory_topic), "",
               "trajectory_msgs/JointTrajectory commands, ROS 2 name", false},
              {"wrench_topic", "string", "\"\"", "", "geometry_msgs/WrenchStamped, ROS 2 name; empty: no wrench", false},
              {"image_topic", "string", "\"\"", "", "sensor_msgs/Image (rgb8 or bgr8), ROS 2 name; empty: no image",
               false},
              {"dds", "table", "", "",
               "the driver's DDS participant, keys as the config's [dds] (domain: else CGDA_DOMAIN, else ROS_DOMAIN_ID)",
               false},
          },
          {}};
  // The numbers before [dds], as listed since the start.
  std::vector<KeySpec> numbers = declared_keys<Ros2Options>();
  out.keys.insert(out.keys.end() - 1, numbers.begin(), numbers.end());
  return out;
}

Ros2Options Ros2Options::from_config(const Config& config) {
  Ros2Options o;
  Keys keys(config);
  o.visit(keys);
  // A ROS 2 topic name; empty only where it means "none" (`optional`).
  auto topic = [&](const char* key, const std::string& def, bool optional) {
    std::string name = config.get_string(key, def);
    if (name.empty()) {
      if (!optional) config.fail(key, "expected a ROS 2 topic name, found an empty string");
      return name;
    }
    try {
      dds::ros2::wire_topic(name);
    } catch (const Error& e) {
      config.fail(key, e.what());
    }
    return name;
  };
  o.joint_states_topic = topic("joint_states_topic", o.joint_states_topic, false);
  o.trajectory_topic = topic("trajectory_topic", o.trajectory_topic, false);
  o.wrench_topic = topic("wrench_topic", "", true);
  o.image_topic = topic("image_topic", "", true);
  if (auto dds = config.optional_section("dds")) o.dds = dds::ParticipantOptions::from_config(*dds);
  o.dds.name = o.dds.name == "cgda" ? "cgda_ros2_robot" : o.dds.name;

  const bool given_limits = config.has("lower") || config.has("upper");
  if (config.has("urdf")) {
    const RobotModel model = RobotModel::load(config.get_path("urdf"));
    o.joints = config.has("joints") ? config.get_strings("joints") : model.joint_names();
    const auto limits = model.joint_limits();
    for (const auto& joint : o.joints) {
      const int i = model.joint_index(joint, config.where("joints"));
      o.lower.push_back(limits[static_cast<std::size_t>(i)].first);
      o.upper.push_back(limits[static_cast<std::size_t>(i)].second);
    }
  } else {
    if (!config.has("joints")) config.fail("joints", "expected the joints (or `urdf`, to take the URDF's)");
    o.joints = config.get_strings("joints");
    if (!given_limits) config.fail("lower", "expected joint limits: lower and upper [rad], or `urdf`");
  }
  if (given_limits) {
    o.lower = config.get_numbers("lower");
    o.upper = config.get_numbers("upper");
    if (o.lower.size() != o.joints.size() || o.upper.size() != o.joints.size())
      config.fail(o.lower.size() != o.joints.size() ? "lower" : "upper",
                  fmt::format("expected {} limits [rad] (one per joint), found {} lower and {} upper", o.joints.size(),
                              o.lower.size(), o.upper.size()));
  }
  try {
    check_options(o);
  } catch (const Error& e) {
    config.fail("joints", e.what());
  }
  return o;
}

// ----------------------------------------------------------------- driver

struct Ros2Robot::Impl {
  explicit Impl(Ros2Options o)
      : options(std::move(o)),
        participant(resolved(options.dds)),
        states_name(shown(options.joint_states_topic)),
        trajectory_name(shown(options.trajectory_topic)),
        joints(options.joints, states_name) {}

  static dds::ParticipantOptions resolved(dds::ParticipantOptions p) {
    p.domain_id = dds::ros2::resolve_domain_id(p.domain_id);
    return p;
  }

  // The latest sample of a wrench or image stream, present and fresh.
  template <typename T>
  dds::Received<T> fresh(const dds::Subscriber<T>& subscriber, const std::string& name, const char* what) const {
    auto latest = subscriber.latest();
    require(latest.has_value(), fmt::format("ros2: no {} received on {}", what, name));
    const double age = latest->age().count();
    require(age <= options.stale_after_s, fmt::format("ros2: the {} stream {} went quiet: last sample {:.3f} s ago "
                                                      "(stale_after_s = {})",
                                                      what, name, age, options.stale_after_s));
    return *latest;
  }

  Ros2Options options;
  dds::Participant participant;
  std::string states_name, trajectory_name, wrench_name, image_name;
  JointPositions joints;  // before `states`: its callback writes here
  std::unique_ptr<dds::Subscriber<msg::JointState>> states;
  std::unique_ptr<dds::Publisher<msg::JointTrajectory>> trajectory;
  std::unique_ptr<dds::Subscriber<msg::WrenchStamped>> wrench;
  std::unique_ptr<dds::Subscriber<msg::Image>> image;
  bool connected = false;
  std::atomic<bool> held{false};  // hold() was called: no more waiting, no more trajectories
  void check_held() const {
    if (held.load())
      throw Error("ros2: motor execution stopped: the robot was told to hold (no trajectory is sent after it)");
  }
};

Ros2Robot::Ros2Robot(const Config& config) : Ros2Robot(Ros2Options::from_config(config)) {}

Ros2Robot::Ros2Robot(Ros2Options options) {
  check_options(options);
  impl_ = std::make_unique<Impl>(std::move(options));
  auto& d = *impl_;
  const auto& o = d.options;
  d.states = std::make_unique<dds::Subscriber<msg::JointState>>(
      d.participant, dds::ros2::wire_topic(o.joint_states_topic), dds::ros2::sensor_data_qos(),
      [&joints = d.joints](const dds::Received<msg::JointState>& s) { joints.take(s.data, s.arrival); });
  // ROS 2's default QoS, plus an AUTOMATIC liveliness lease: a controller
  // that asks for one (cgda-world) notices this host die within it, and one
  // that asks for none (ROS 2's default) still matches.
  dds::Qos trajectory_qos = dds::ros2::default_qos();
  trajectory_qos.liveliness_lease_s = dds::kCommandLease_s;
  d.trajectory = std::make_unique<dds::Publisher<msg::JointTrajectory>>(
      d.participant, dds::ros2::wire_topic(o.trajectory_topic), trajectory_qos);
  if (!o.wrench_topic.empty()) {
    d.wrench_name = shown(o.wrench_topic);
    d.wrench = std::make_unique<dds::Subscriber<msg::WrenchStamped>>(
        d.participant, dds::ros2::wire_topic(o.wrench_topic), dds::ros2::sensor_data_qos());
  }
  if (!o.image_topic.empty()) {
    d.image_name = shown(o.image_topic);
    d.image = std::make_unique<dds::Subscriber<msg::Image>>(d.participant, dds::ros2::wire_topic(o.image_topic),
                                                            dds::ros2::sensor_data_qos());
  }
}

Ros2Robot::~Ros2Robot() = default;

const std::vector<std::string>& Ros2Robot::joint_names() const { return impl_->options.joints; }
const Ros2Options& Ros2Robot::options() const { return impl_->options; }
int Ros2Robot::domain_id() const { return impl_->participant.domain_id(); }

// The ROS 2 side must be there: every joint named by a JointState, a reader
// of the trajectories (the controller) and a first wrench and image when
// configured, within startup_timeout_s. Waited for at first use, so that
// `cgda-host --check` checks a config with no robot running.
void Ros2Robot::connect() {
  auto& d = *impl_;
  if (d.connected) return;
  const auto& o = d.options;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(Seconds(o.startup_timeout_s));
  auto remaining = [&] { return std::max(Seconds(0), Seconds(deadline - Clock::now())); };
  const std::string hint = fmt::format(" within startup_timeout_s = {} s (is the ROS 2 side running, on DDS domain {}?)",
                                       o.startup_timeout_s, d.participant.domain_id());
  // No JointState at all: a silent domain asks whether the ROS 2 side
  // runs; one where discovery saw something says what.
  const auto silent = [&] {
    const std::string seen = dds::what_discovery_saw(d.participant);
    return seen.empty() ? hint : fmt::format(" within startup_timeout_s = {} s: {}", o.startup_timeout_s, seen);
  };
  // Every wait in slices of kStopSlice, looking for a stop (hold(), from
  // the host's signal thread) between them, not once startup_timeout_s is over.
  const auto waited = [&](const auto& attempt) {
    for (;;) {
      d.check_held();
      const Seconds left = remaining();
      const Seconds slice = std::min(left, Seconds(kStopSlice));
      if (attempt(slice)) return true;
      if (left <= slice) return false;
    }
  };
  for (std::uint64_t seen = d.states->received(); !d.joints.missing().empty() && remaining().count() > 0;) {
    d.check_held();
    seen = d.states->wait_for_sample(seen, std::min(remaining(), Seconds(kStopSlice)));
  }
  if (d.joints.refused() > 0) d.joints.check(o.stale_after_s);  // a malformed sample: say so first
  if (d.states->received() == 0) throw Error(fmt::format("ros2: no JointState on {}{}", d.states_name, silent()));
  const std::string missing = d.joints.missing();
  require(missing.empty(), fmt::format("ros2: no JointState on {} names joint(s) {}{}", d.states_name, missing, hint));
  require(waited([&](Seconds slice) { return d.trajectory->wait_for_matched(1, slice); }),
          fmt::format("ros2: nobody reads the trajectories on {} (is the joint_trajectory_controller active?){}",
                      d.trajectory_name, hint));
  if (d.wrench)
    require(waited([&](Seconds slice) { return d.wrench->wait_for_newer(0, slice).has_value(); }),
            fmt::format("ros2: no wrench on {}{}", d.wrench_name, hint));
  if (d.image)
    require(waited([&](Seconds slice) { return d.image->wait_for_newer(0, slice).has_value(); }),
            fmt::format("ros2: no image on {}{}", d.image_name, hint));
  d.connected = true;
}

void Ros2Robot::execute(std::span<const double> target_span, std::uint32_t /*move*/) {
  connect();
  auto& d = *impl_;
  const auto& o = d.options;
  require(target_span.size() == o.joints.size(),
          fmt::format("ros2: expected {} joint targets ({}), found {}", o.joints.size(), fmt::join(o.joints, ", "),
                      target_span.size()));
  // Refuse the whole move before anything is sent.
  std::vector<double> target(target_span.begin(), target_span.end());
  for (std::size_t i = 0; i < target.size(); ++i) {
    require(std::isfinite(target[i]),
            fmt::format("ros2: target of joint '{}' is not finite; nothing was sent", o.joints[i]));
    require(target[i] >= o.lower[i] - kLimitSlack && target[i] <= o.upper[i] + kLimitSlack,
            fmt::format("ros2: target of joint '{}' is {} rad, outside its limits [{}, {}] rad; nothing was sent",
                        o.joints[i], target[i], o.lower[i], o.upper[i]));
    target[i] = std::clamp(target[i], o.lower[i], o.upper[i]);
  }
  require(d.trajectory->matched() > 0,
          fmt::format("ros2: nobody reads the trajectories on {} any more; nothing was sent", d.trajectory_name));
  d.check_held();
  const auto start = d.joints.check(o.stale_after_s);
  double farthest = 0;
  for (std::size_t i = 0; i < target.size(); ++i) farthest = std::max(farthest, std::abs(target[i] - start[i]));
  const double duration = std::max(o.min_duration_s, farthest / o.max_velocity);

  // One point, positions only: joint_trajectory_controller interpolates
  // linearly from where the joints are, so no joint moves faster than
  // max_velocity. Stamp 0: start on receipt (no clock shared with the robot).
  msg::JointTrajectory command;
  command.joint_names(o.joints);
  msg::JointTrajectoryPoint point;
  point.positions(target);
  point.time_from_start(dds::ros2::to_duration(duration));
  command.points({point});
  const auto sent = Clock::now();
  require(d.trajectory->write(command), fmt::format("ros2: DDS refused the trajectory on {}", d.trajectory_name));
  const auto due = sent + std::chrono::duration_cast<Clock::duration>(Seconds(duration));
  std::vector<double> last_seen = start;
  auto last_motion = sent;

  // Over once every joint reports, after the trajectory was sent, being
  // within the tolerance of the target.
  const auto deadline = sent + std::chrono::duration_cast<Clock::duration>(Seconds(duration + o.settle_timeout_s));
  for (std::uint64_t seen = d.states->received();;) {
    d.joints.check(o.stale_after_s);
    const auto now_state = d.joints.snapshot();
    std::string off;
    bool there = true;
    for (std::size_t i = 0; i < target.size(); ++i) {
      const bool late = now_state.arrival[i] <= sent;
      const double error = std::abs(now_state.positions[i] - target[i]);
      if (late || error > o.tolerance) {
        there = false;
        if (error > o.tolerance)
          off += fmt::format("{}{} at {:.4f} rad (target {:.4f})", off.empty() ? "" : "; ", o.joints[i],
                             now_state.positions[i], target[i]);
      }
    }
    if (there) return;
    d.check_held();
    const auto now = Clock::now();
    double moved = 0;
    for (std::size_t i = 0; i < target.size(); ++i)
      moved = std::max(moved, std::abs(now_state.positions[i] - last_seen[i]));
    if (moved > o.tolerance / 4) {
      last_seen = now_state.positions;
      last_motion = now;
    } else if (now >= due && now - last_motion >= kResendAfter) {
      // Still, short of the target, after the trajectory's time: the same
      // point again, timed from where the joints are.
      double left = 0;
      for (std::size_t i = 0; i < target.size(); ++i)
        left = std::max(left, std::abs(target[i] - now_state.positions[i]));
      command.points()[0].time_from_start(dds::ros2::to_duration(std::max(o.min_duration_s, left / o.max_velocity)));
      require(d.trajectory->write(command), fmt::format("ros2: DDS refused the trajectory on {}", d.trajectory_name));
      last_motion = now;
    }
    if (now >= deadline) {
      throw Error(fmt::format(
          "ros2: motor execution timed out: {:.3f} s after the trajectory's time_from_start ({:.3f} s, sent on {}), "
          "{} reports {}",
          o.settle_timeout_s, duration, d.trajectory_name, d.states_name,
          off.empty() ? std::string("no joint state since the trajectory was sent") : off));
    }
    seen = d.states->wait_for_sample(seen, std::min({Seconds(deadline - now), Seconds(o.stale_after_s / 4),
                                                      Seconds(kStopSlice)}));
  }
}

void Ros2Robot::hold() noexcept { impl_->held.store(true); }

SensorData Ros2Robot::perceive() {
  connect();
  auto& d = *impl_;
  SensorData out;
  out.joint_names = d.options.joints;
  out.joint_positions = d.joints.check(d.options.stale_after_s, &out.time_s);
  if (d.wrench) out.wrench = wrench_from_ros(d.fresh(*d.wrench, d.wrench_name, "wrench").data, d.wrench_name);
  if (d.image) out.image = image_from_ros(d.fresh(*d.image, d.image_name, "image").data, d.image_name);
  return out;
}

}  // namespace cgda::ros2
