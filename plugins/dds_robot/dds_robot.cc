#include "dds_robot.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/dds/wire_text.h"
#include "cgda/error.h"
#include "dds_robot_samples.h"
#include "velocity_limited_path.h"

namespace cgda::dds_robot {

namespace msg = cgda::msg;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

namespace {

// While the driver waits for the robot to get there, it sends the target
// again this often.
constexpr auto kResendAfter = std::chrono::milliseconds(250);
// The longest a wait for the robot side goes without looking for a stop.
constexpr auto kStopSlice = std::chrono::milliseconds(100);

}  // namespace

// ----------------------------------------------------------------- driver

// Samples of one stream dropped as malformed, counted by cause (filled by
// the subscriber's check, on a DDS thread).
class Drops {
 public:
  // The check for the subscriber: counts a fault by its cause and gives
  // the subscriber its text (empty: the sample is fine).
  template <typename Check>
  auto counting(Check check) {
    return [this, check](const auto& sample) {
      SampleFault fault = check(sample);
      if (!fault.cause.empty()) {
        std::lock_guard lock(mutex_);
        ++by_cause_[fault.cause];
      }
      return fault.text;
    };
  }
  // "(400 without a joint of the part, 12 with a position not finite)", or
  // empty when none was dropped.
  std::string by_cause() const {
    std::lock_guard lock(mutex_);
    if (by_cause_.empty()) return {};
    std::string out;
    for (const auto& [cause, n] : by_cause_) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", n, cause);
    return " (" + out + ")";
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::uint64_t> by_cause_;
};

struct PartLink {
  BodyPart part;
  std::string state_topic;
  std::string command_topic;
  std::size_t offset = 0;  // of this part's joints in the full joint vector
  std::unique_ptr<Drops> drops = std::make_unique<Drops>();  // before `states`, which fills it
  std::unique_ptr<dds::Subscriber<msg::JointState>> states;
  std::unique_ptr<dds::Publisher<msg::JointCommand>> commands;
};

struct DdsRobot::Impl {
  explicit Impl(DdsRobotOptions o) : options(std::move(o)), participant(options.dds) {}

  // The latest sample of a stream, checked for presence and freshness:
  // `what` names a sample ("joint state"), `stream` and `sample` word the
  // message ("camera", "frame").
  // A second writer on the stream stops the run (cgda::Error naming the
  // topic and both writers); malformed samples are warned about.
  template <typename T>
  dds::Received<T> fresh(const dds::Subscriber<T>& subscriber, const Drops& drops, const std::string& topic,
                         const char* what, const char* stream, const char* sample) const {
    subscriber.require_one_writer();
    const std::uint64_t malformed = subscriber.rejected();
    std::string dropped;
    if (malformed > 0) {
      dropped = fmt::format("; {} malformed sample(s) dropped{}, the last: {}", malformed, drops.by_cause(),
                            subscriber.last_rejection());
      auto& warned = warned_[topic];
      // One warning a malformed sample, at most a few, then every hundredth.
      for (; warned < malformed; ++warned)
        if (warned < 5 || (warned + 1) % 100 == 0)
          std::cerr << fmt::format("{}: warning: '{}': dropped malformed sample {} ({})\n", options.plugin, topic, warned + 1,
                                   subscriber.last_rejection());
    }
    auto latest = subscriber.latest();
    require(latest.has_value(), fmt::format("{}: no {} received on '{}'{}", options.plugin, what, topic, dropped));
    const double age = latest->age().count();
    require(age <= options.stale_after_s,
            fmt::format("{}: the {} stream '{}' went quiet: last valid {} {:.3f} s ago (stale_after_s = {}){}",
                        options.plugin, stream, topic, sample, age, options.stale_after_s, dropped));
    return *latest;
  }

  // The latest state of a part, checked for presence and freshness.
  dds::Received<msg::JointState> fresh_state(const PartLink& link) const {
    return fresh(*link.states, *link.drops, link.state_topic, "joint state", "joint state", "sample");
  }

  // Why the robot side does not obey this driver on `link`, in its own
  // words (JointState.refusing and .controller); empty when it says nothing
  // against it.
  static std::string not_obeyed(const PartLink& link, const msg::JointState& s) {
    if (!s.refusing().empty())
      return fmt::format("the robot side refuses every command on '{}': {}", link.command_topic,
                         dds::wire_text(s.refusing(), 200));
    const std::string mine = link.commands->guid();
    if (!s.controller().empty() && s.controller().rfind(mine, 0) != 0)
      return fmt::format("the robot side follows another controller on '{}', {}, not this host's writer {}",
                         link.command_topic, dds::wire_text(s.controller(), 200), mine);
    return {};
  }

  // The part's joint positions from one of its states, matched by name.
  std::vector<double> positions(const PartLink& link, const msg::JointState& state) const {
    return state_positions(state, link.part.joints, link.state_topic, options.plugin);
  }

  std::vector<double> current_positions(double* newest_stamp_s = nullptr) const {
    std::vector<double> out(joint_names.size());
    double newest = 0;
    for (const auto& link : parts) {
      const auto state = fresh_state(link);
      const auto p = positions(link, state.data);
      std::copy(p.begin(), p.end(), out.begin() + static_cast<long>(link.offset));
      newest = std::max(newest, dds::to_seconds(state.data.stamp()));
    }
    if (newest_stamp_s) *newest_stamp_s = newest;
    return out;
  }

  // A setpoint of execute()'s path; none once hold() was called, whose
  // command (the measured position) stays the last one sent.
  void send(const std::vector<double>& setpoint) {
    std::lock_guard lock(send_mutex);
    if (held.load()) throw Error(stopped_message());
    send_locked(setpoint);
  }

  std::string stopped_message() const {
    return options.plugin + ": motor execution stopped: the robot was told to hold (its last command is where it was)";
  }

  void send_locked(const std::vector<double>& setpoint) {
    const auto stamp = dds::now_stamp();
    for (auto& link : parts) {
      msg::JointCommand command;
      command.stamp(stamp);
      command.part(link.part.name);
      command.id(next_id++);
      command.move(move);
      command.names(link.part.joints);
      command.positions(std::vector<double>(setpoint.begin() + static_cast<long>(link.offset),
                                            setpoint.begin() + static_cast<long>(link.offset + link.part.joints.size())));
      command.max_velocity(options.max_velocity);
      require(link.commands->write(command), fmt::format("{}: DDS refused the command on '{}'", options.plugin, link.command_topic));
    }
  }

  // Throws if any state stream has gone quiet.
  void check_streams() const {
    for (const auto& link : parts) fresh_state(link);
  }

  DdsRobotOptions options;
  dds::Participant participant;
  std::vector<PartLink> parts;
  std::vector<std::string> joint_names;
  std::vector<double> lower;
  std::vector<double> upper;
  std::string wrench_topic;
  std::string image_topic;
  Drops wrench_drops, image_drops;  // before the subscribers, which fill them
  std::unique_ptr<dds::Subscriber<msg::Wrench>> wrench;
  std::unique_ptr<dds::Subscriber<msg::Image>> image;
  unsigned long long next_id = 1;  // guarded by send_mutex
  // The host's number of the move being streamed, carried by every command
  // of it (hold()'s too: the stop ends that move, it starts none); guarded
  // by send_mutex.
  std::uint32_t move = 0;
  std::atomic<bool> connected{false};  // the robot side answered (connect())
  // hold(): from another thread than execute()'s; send_mutex orders its
  // command after any setpoint of the path.
  std::atomic<bool> held{false};
  std::mutex send_mutex;
  mutable std::map<std::string, std::uint64_t> warned_;  // malformed samples warned about, by topic
};

DdsRobot::DdsRobot(const Config& config) : DdsRobot(DdsRobotOptions::from_config(config)) {}

DdsRobot::DdsRobot(DdsRobotOptions options) {
  options.check();
  impl_ = std::make_unique<Impl>(std::move(options));
  auto& o = impl_->options;
  for (const auto& part : o.parts) {
    PartLink link;
    link.part = part;
    link.state_topic = dds::topics::joint_state(o.robot, part.name);
    link.command_topic = dds::topics::joint_command(o.robot, part.name);
    link.offset = impl_->joint_names.size();
    // Each stream from one writer (pinned: any robot side's writer will do,
    // see cgda::dds::Qos::one_writer), malformed samples dropped.
    link.states = std::make_unique<dds::Subscriber<msg::JointState>>(
        impl_->participant, link.state_topic, dds::Qos::sensor().from_one_writer(),
        dds::Subscriber<msg::JointState>::Callback{},
        link.drops->counting([part](const msg::JointState& s) { return check_state(part.joints, s); }));
    link.commands = std::make_unique<dds::Publisher<msg::JointCommand>>(impl_->participant, link.command_topic,
                                                                         dds::Qos::command());
    impl_->joint_names.insert(impl_->joint_names.end(), part.joints.begin(), part.joints.end());
    impl_->lower.insert(impl_->lower.end(), part.lower.begin(), part.lower.end());
    impl_->upper.insert(impl_->upper.end(), part.upper.begin(), part.upper.end());
    impl_->parts.push_back(std::move(link));
  }
  if (!o.wrench_sensor.empty()) {
    impl_->wrench_topic = dds::topics::wrench(o.robot, o.wrench_sensor);
    impl_->wrench = std::make_unique<dds::Subscriber<msg::Wrench>>(
        impl_->participant, impl_->wrench_topic, dds::Qos::sensor().from_one_writer(),
        dds::Subscriber<msg::Wrench>::Callback{}, impl_->wrench_drops.counting(&check_wrench));
  }
  if (!o.camera.empty()) {
    impl_->image_topic = dds::topics::image(o.robot, o.camera);
    impl_->image = std::make_unique<dds::Subscriber<msg::Image>>(impl_->participant, impl_->image_topic,
                                                                  dds::Qos::sensor().from_one_writer(),
                                                                  dds::Subscriber<msg::Image>::Callback{},
                                                                  impl_->image_drops.counting(&check_image));
  }

}

// The robot side must be there: a first sample of every stream and a reader
// of every command topic, within startup_timeout_s. Waited for at the first
// motor execution or perception, not when the driver is made, so that
// `cgda-host --check` checks a config with no robot running.
void DdsRobot::connect() {
  if (impl_->connected) return;
  auto& o = impl_->options;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(Seconds(o.startup_timeout_s));
  auto remaining = [&] { return std::max(Seconds(0), Seconds(deadline - Clock::now())); };
  const std::string hint = fmt::format(" within startup_timeout_s = {} s (is the robot side running, on DDS domain {}?)",
                                       o.startup_timeout_s, impl_->participant.domain_id());
  // A silent domain asks whether the robot side runs; one where discovery
  // saw something says what (for the first stream: once states came, the
  // robot side is there).
  const auto silent = [&] {
    const std::string seen = dds::what_discovery_saw(impl_->participant);
    return seen.empty() ? hint : fmt::format(" within startup_timeout_s = {} s: {}", o.startup_timeout_s, seen);
  };
  // Nothing valid came on a stream. If samples came and were dropped as
  // malformed, the robot side is running and sends what this driver cannot
  // take: say that, with the count and the last reason, rather than ask
  // whether it runs.
  const auto none = [&](const auto& subscriber, const Drops& drops, const char* what, const std::string& topic,
                        bool first) {
    const std::uint64_t dropped = subscriber.rejected();
    if (dropped == 0) return fmt::format("{}: no {} on '{}'{}", o.plugin, what, topic, first ? silent() : hint);
    return fmt::format("{}: no valid {} on '{}' within startup_timeout_s = {} s: {} sample(s) arrived and were "
                       "dropped as malformed{}, the last: {}",
                       o.plugin, what, topic, o.startup_timeout_s, dropped, drops.by_cause(), subscriber.last_rejection());
  };
  // Each wait in slices of kStopSlice, so that a stop (hold(), called from
  // the host's signal thread) ends it within one slice, not after the whole
  // startup_timeout_s (up to an hour).
  const auto waited = [&](const auto& attempt) {
    for (;;) {
      if (impl_->held.load()) throw Error(impl_->stopped_message());
      const Seconds left = remaining();
      const Seconds slice = std::min(left, Seconds(kStopSlice));
      if (attempt(slice)) return true;
      if (left <= slice) return false;
    }
  };
  const auto sample = [&](const auto& subscriber) {
    return waited([&](Seconds slice) { return subscriber.wait_for_newer(0, slice).has_value(); });
  };
  for (const auto& link : impl_->parts) {
    const bool first = &link == &impl_->parts.front();
    if (!sample(*link.states)) throw Error(none(*link.states, *link.drops, "joint state", link.state_topic, first));
    require(waited([&](Seconds slice) { return link.commands->wait_for_matched(1, slice); }),
            fmt::format("{}: nobody reads the commands on '{}'{}", o.plugin, link.command_topic, hint));
  }
  if (impl_->wrench && !sample(*impl_->wrench))
    throw Error(none(*impl_->wrench, impl_->wrench_drops, "wrench", impl_->wrench_topic, false));
  if (impl_->image && !sample(*impl_->image))
    throw Error(none(*impl_->image, impl_->image_drops, "image", impl_->image_topic, false));
  impl_->connected = true;
}

DdsRobot::~DdsRobot() = default;

const std::vector<std::string>& DdsRobot::joint_names() const { return impl_->joint_names; }
const DdsRobotOptions& DdsRobot::options() const { return impl_->options; }

void DdsRobot::execute(std::span<const double> target_span, std::uint32_t move) {
  connect();
  auto& d = *impl_;
  const auto& o = d.options;
  require(target_span.size() == d.joint_names.size(),
          fmt::format("{}: expected {} joint targets ({}), found {}", o.plugin, d.joint_names.size(),
                      fmt::join(d.joint_names, ", "), target_span.size()));
  const std::vector<double> target(target_span.begin(), target_span.end());
  // Refuse the whole move before anything is sent.
  for (std::size_t i = 0; i < target.size(); ++i) {
    require(std::isfinite(target[i]), fmt::format("{}: target of joint '{}' is not finite; nothing was sent",
                                                  o.plugin, d.joint_names[i]));
    require(target[i] >= d.lower[i] && target[i] <= d.upper[i],
            fmt::format("{}: target of joint '{}' is {} rad, outside its limits [{}, {}] rad; nothing was sent",
                        o.plugin, d.joint_names[i], target[i], d.lower[i], d.upper[i]));
  }
  for (const auto& link : d.parts) {
    require(link.commands->matched() > 0,
            fmt::format("{}: nobody reads the commands on '{}' any more; nothing was sent", o.plugin,
                        link.command_topic));
  }
  {
    std::lock_guard lock(d.send_mutex);
    d.move = move;
  }
  // From where the robot is (held inside the limits, so that no setpoint
  // leaves them even if the robot rests slightly beyond one).
  auto start = d.current_positions();
  for (std::size_t i = 0; i < start.size(); ++i) start[i] = std::clamp(start[i], d.lower[i], d.upper[i]);
  const VelocityLimitedPath path(start, target, o.max_velocity, o.max_acceleration);

  // Stream the path in real time: the setpoint sent at t is the path's at t,
  // so the commanded motion never exceeds max_velocity nor max_acceleration. Every setpoint
  // carries the host's move number, by which cgda-world tells moves apart.
  // The first is the start itself, where the robot is, for a robot side that
  // tells moves apart by timing instead (as cgda-world does for commands
  // without a number): it must not depend on how soon this thread ran again.
  const auto t0 = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(Seconds(o.command_period_s));
  for (auto tick = t0;; tick += period) {
    double t = tick == t0 ? 0.0 : Seconds(Clock::now() - t0).count();
    // No setpoint a hair before the target: the path slows down at its end,
    // and a robot side that tells moves apart by a setpoint at a position it
    // already reached (by timing) would take the target for a new move.
    if (t > 0 && path.duration_s() - t < 0.5 * o.command_period_s) t = path.duration_s();
    d.send(path.at(t));
    d.check_streams();
    if (t >= path.duration_s()) break;
    std::this_thread::sleep_until(tick + period);
  }
  const auto sent = Clock::now();
  auto last_sent = sent;

  // Wait until every part reports, after the final command, being within
  // the tolerance of the target.
  const auto deadline = sent + std::chrono::duration_cast<Clock::duration>(Seconds(o.settle_timeout_s));
  for (;;) {
    std::string off, why;
    bool far = false;  // a joint beyond the tolerance (not merely still moving or no fresh state)
    const PartLink* waiting = nullptr;
    for (const auto& link : d.parts) {
      const auto state = d.fresh_state(link);
      const auto p = d.positions(link, state.data);
      bool there = state.arrival > sent;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double want = target[link.offset + i];
        if (std::abs(p[i] - want) > o.tolerance) {
          there = false;
          far = true;
          off += fmt::format("{}{} at {:.4f} rad (target {:.4f}, on '{}')", off.empty() ? "" : "; ",
                             link.part.joints[i], p[i], want, link.state_topic);
        }
      }
      // And at rest, when the robot reports velocities: an arm that slows
      // down (acceleration-limited) into its target is not there until it
      // stopped, so perception sees where it stays.
      for (std::size_t k = 0; k < state.data.velocities().size(); ++k) {
        if (std::abs(state.data.velocities()[k]) > o.tolerance) {
          there = false;
          off += fmt::format("{}{} moving at {:.4f} rad/s (on '{}')", off.empty() ? "" : "; ",
                             state.data.names()[k], state.data.velocities()[k], link.state_topic);
        }
      }
      if (!there && why.empty()) why = Impl::not_obeyed(link, state.data);
      if (!there && waiting == nullptr) waiting = &link;
    }
    if (waiting == nullptr) return;
    if (d.held.load()) throw Error(d.stopped_message());
    const auto now = Clock::now();
    if (now >= deadline) {
      throw Error(fmt::format("{}: motor execution timed out {} s after the path ended (settle_timeout_s): {}{}",
                              o.plugin, o.settle_timeout_s,
                              off.empty() ? std::string("no state arrived after the final command") : off,
                              why.empty() ? std::string() : "; " + why));
    }
    // Not there yet: the final setpoint again, now and then, with a new id.
    // A robot side that held (a liveliness lapse under load, a released
    // e-stop) waits for a new command; one that is merely slow gets the
    // same target again; never one that is there already (within the
    // tolerance), which a robot side counting by timing would take for a
    // new move (cgda-world, by number, would not).
    if (far && now - last_sent >= kResendAfter) {
      d.send(target);
      last_sent = now;
    }
    const auto wait = std::min(Seconds(deadline - now), Seconds(o.stale_after_s / 4));
    waiting->states->wait_for_sample(waiting->states->received(), wait);
  }
}

// Stop where the robot is: its measured position (inside the limits) as
// the command, after which execute() sends nothing more. With no fresh
// state (a stream gone quiet) no stale position is commanded: the robot
// side then holds on its own (docs/topics.md).
void DdsRobot::hold() noexcept {
  auto& d = *impl_;
  d.held.store(true);
  if (!d.connected.load()) return;  // nothing was ever commanded
  try {
    std::lock_guard lock(d.send_mutex);
    auto here = d.current_positions();
    for (std::size_t i = 0; i < here.size(); ++i) here[i] = std::clamp(here[i], d.lower[i], d.upper[i]);
    d.send_locked(here);
  } catch (...) {
    // No fresh state, or DDS refused the write: nothing better to send.
  }
}

SensorData DdsRobot::perceive() {
  connect();
  auto& d = *impl_;
  SensorData out;
  out.joint_names = d.joint_names;
  out.joint_positions = d.current_positions(&out.time_s);
  if (d.wrench) {
    const auto w = d.fresh(*d.wrench, d.wrench_drops, d.wrench_topic, "wrench", "wrench", "sample");
    out.wrench = wrench_of(w.data, d.wrench_topic, d.options.plugin);
  }
  if (d.image) {
    const auto frame = d.fresh(*d.image, d.image_drops, d.image_topic, "image", "camera", "frame");
    out.image = image_of(frame.data, d.image_topic, d.options.plugin);
  }
  return out;
}

}  // namespace cgda::dds_robot
