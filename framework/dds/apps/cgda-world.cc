// cgda-world: the robot side of a DDS run on a machine with no robot. It
// serves a simulator world (the `simbody` plugin, loaded through
// cgda::PluginLoader from the config's [simulator] table, like the
// `simulated` robot plugin does) over the same topics as the real TEO
// (docs/topics.md), as the `teo` driver expects them:
//   ROBOT/PART/state    joint states of every body part, at state_rate_hz
//   ROBOT/SENSOR/wrench the wrist wrench, at state_rate_hz (worlds that sense one)
//   ROBOT/CAMERA/rgb    the camera image, at image_rate_hz and whenever the
//                       arm arrives at a commanded position (worlds with a camera)
//   ROBOT/PART/command  read: the arm moves toward the latest command at a
//                       finite joint speed, in small Simulator::move() steps,
//                       so that the world follows the path (the brush paints
//                       every cell it sweeps, contact changes on the way).
// Scripted interventions (a person painting cells, moving the board,
// pushing the arm) are those of the simulated robot: [[interventions]] with
// after_step or at_time_s, what, and the intervention's keys.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cgda/config.h"
#include "cgda/intervention.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"
#include "cgda/host.h"
#include "cgda/plugin.h"
#include "cgda/simulator.h"

namespace {

namespace msg = cgda::msg;
namespace dds = cgda::dds;
using cgda::Intervention;
using cgda::read_interventions;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

std::atomic<bool> stop_requested{false};
extern "C" void on_signal(int) { stop_requested = true; }

// Exit status: 0 ok (stopped by --duration or a signal), 1 the world
// failed while running, 2 the config or the command line is wrong.
constexpr int kRunFailed = 1;
constexpr int kConfigError = 2;

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// ------------------------------------------------------------------ config

struct Part {
  std::string name;
  std::vector<std::string> joints;
  std::vector<int> index;  // of each joint in the simulator's joint vector
  std::string state_topic;
  std::string command_topic;
};

// The [robot] table: what the world looks like from DDS.
struct WorldOptions {
  std::string robot = "teo";
  std::vector<Part> parts;
  std::string wrench_sensor = "jr3";  // published when the world senses a wrench
  std::string camera = "camera";      // published when the world renders an image
  double max_velocity = 2.0;          // [rad/s]: the fastest any joint follows a command
  double state_rate_hz = 200;         // joint states (and wrench)
  double image_rate_hz = 15;          // camera frames when nothing moves
  // The last motor execution of a run is over once the arm has been at its
  // last command for rest_s (see MotorExecutions).
  double rest_s = 0.1;
  double progress_period_s = 5;  // a progress line on stderr every so often (0: none)
};

WorldOptions read_options(const cgda::Config& robot, const cgda::Simulator& world) {
  WorldOptions o;
  o.robot = robot.get_string("name", o.robot);
  o.wrench_sensor = robot.get_string("wrench", o.wrench_sensor);
  o.camera = robot.get_string("camera", o.camera);
  o.max_velocity = robot.get_number("max_velocity", o.max_velocity, 1e-3, 100.0);
  o.state_rate_hz = robot.get_number("state_rate_hz", o.state_rate_hz, 1.0, 2000.0);
  o.image_rate_hz = robot.get_number("image_rate_hz", o.image_rate_hz, 0.1, 200.0);
  o.rest_s = robot.get_number("rest_s", o.rest_s, 1e-3, 60.0);
  o.progress_period_s = robot.get_number("progress_period_s", o.progress_period_s, 0.0, 3600.0);
  auto checked_topic = [&](const char* key, auto make) {
    try {
      make();
    } catch (const cgda::Error& e) {
      robot.fail(key, e.what());
    }
  };
  checked_topic("name", [&] { dds::topics::joint_state(o.robot, "part"); });
  if (!o.wrench_sensor.empty()) checked_topic("wrench", [&] { dds::topics::wrench(o.robot, o.wrench_sensor); });
  if (!o.camera.empty()) checked_topic("camera", [&] { dds::topics::image(o.robot, o.camera); });

  const auto& sim_joints = world.joint_names();
  if (!robot.has("parts"))
    robot.fail("parts", fmt::format("expected [[robot.parts]] tables (name, joints) covering the world's joints "
                                    "({}), found none",
                                    join(sim_joints)));
  std::vector<std::string> owner(sim_joints.size());  // part of each simulator joint
  for (const auto& t : robot.get_tables("parts")) {
    Part part;
    part.name = t.get_string("name");
    part.joints = t.get_strings("joints");
    if (part.joints.empty()) t.fail("joints", "expected at least one joint name, found an empty list");
    try {
      part.state_topic = dds::topics::joint_state(o.robot, part.name);
      part.command_topic = dds::topics::joint_command(o.robot, part.name);
    } catch (const cgda::Error& e) {
      t.fail("name", e.what());
    }
    for (const auto& joint : part.joints) {
      const auto it = std::find(sim_joints.begin(), sim_joints.end(), joint);
      if (it == sim_joints.end())
        t.fail("joints", fmt::format("joint '{}' is not a joint of the world; its joints: {}", joint, join(sim_joints)));
      const auto i = static_cast<std::size_t>(it - sim_joints.begin());
      if (!owner[i].empty())
        t.fail("joints", fmt::format("joint '{}' is already in body part '{}'", joint, owner[i]));
      owner[i] = part.name;
      part.index.push_back(static_cast<int>(i));
    }
    for (const auto& other : o.parts)
      if (other.name == part.name) t.fail("name", fmt::format("body part '{}' is listed twice", part.name));
    o.parts.push_back(std::move(part));
  }
  return o;
}

// ---------------------------------------------------------------- commands

// One accepted command, for telling motor executions apart: its stamp [s]
// and whether it stands still next to the part's previous command.
struct CommandEvent {
  double stamp_s = 0;
  bool still = false;
};

// The latest command of one body part, as the DDS thread left it.
struct Inbox {
  std::mutex mutex;
  bool fresh = false;
  unsigned long long id = 0;
  std::vector<std::pair<int, double>> targets;  // (simulator joint, position [rad])
  double max_velocity = 0;
  std::vector<CommandEvent> events;             // since the main loop last looked
  long accepted = 0;
  long refused = 0;
  std::string last_refusal;  // printed by the main loop
};

// Counts motor executions in the command stream (after_step interventions
// need them). The teo driver streams each move as a path that starts where
// the arm is: its first setpoint (every part commanded with one stamp) is,
// to a few microseconds of motion, a position the world published; the
// later ones lead the arm. So a setpoint "at a published position" starts a
// motor execution and ends the one before; the last one of a run ends when
// the arm has been at its command for rest_s. "At" means within
// max_velocity times kStillFor, a few hundred times less than a path's step
// per command (a path's final, shorter step is rarely that short).
class MotorExecutions {
 public:
  static constexpr double kStillFor = 50e-6;  // [s]

  void command(const CommandEvent& e, Clock::time_point arrival) {
    auto& s = setpoints_[e.stamp_s];
    s.still = s.commands == 0 ? e.still : s.still && e.still;
    ++s.commands;
    s.arrival = arrival;
    last_command_ = arrival;
  }

  // Motor executions that ended by `now` (cumulative).
  int update(Clock::time_point now, bool at_goal, double rest_s) {
    // A setpoint is complete once a newer one came, or a few ms after its
    // last command (the parts of one setpoint arrive back to back).
    while (!setpoints_.empty()) {
      const auto first = setpoints_.begin();
      const bool newer = setpoints_.size() > 1;
      if (!newer && now - first->second.arrival < std::chrono::milliseconds(10)) break;
      if (first->second.still && in_progress_) ++ended_;
      in_progress_ = true;
      setpoints_.erase(first);
    }
    if (in_progress_ && setpoints_.empty() && at_goal && Seconds(now - last_command_).count() >= rest_s) {
      ++ended_;
      in_progress_ = false;
    }
    return ended_;
  }

 private:
  struct Setpoint {
    bool still = true;
    int commands = 0;
    Clock::time_point arrival;
  };
  std::map<double, Setpoint> setpoints_;  // by stamp, not yet complete
  bool in_progress_ = false;
  int ended_ = 0;
  Clock::time_point last_command_;
};

// Checks one command against its part; the refusal reason, or empty.
std::string check_command(const Part& part, const msg::JointCommand& c) {
  if (c.names().size() != c.positions().size())
    return fmt::format("{} names but {} positions", c.names().size(), c.positions().size());
  if (c.names().empty()) return "no joints";
  if (!(std::isfinite(c.max_velocity()) && c.max_velocity() > 0))
    return fmt::format("max_velocity must be > 0 [rad/s], found {}", c.max_velocity());
  for (std::size_t k = 0; k < c.names().size(); ++k) {
    if (std::find(part.joints.begin(), part.joints.end(), c.names()[k]) == part.joints.end())
      return fmt::format("joint '{}' is not in body part '{}' ({})", c.names()[k], part.name, join(part.joints));
    if (!std::isfinite(c.positions()[k])) return fmt::format("joint '{}': position is not finite", c.names()[k]);
  }
  return {};
}

// ------------------------------------------------------------------- world

// The joint positions the world published lately, for MotorExecutions.
class PublishedPositions {
 public:
  void add(Clock::time_point t, const std::vector<double>& q) {
    std::lock_guard lock(mutex_);
    recent_.emplace_back(t, q);
    while (!recent_.empty() && t - recent_.front().first > std::chrono::seconds(1)) recent_.pop_front();
  }
  // Whether every (joint, position) is within `tolerance` of one published state.
  bool contains(const std::vector<std::pair<int, double>>& targets, double tolerance) const {
    std::lock_guard lock(mutex_);
    if (recent_.empty()) return true;  // nothing published yet: a first command starts a motion
    for (const auto& [t, q] : recent_) {
      bool all = true;
      for (const auto& [i, position] : targets)
        if (!(std::abs(position - q[static_cast<std::size_t>(i)]) <= tolerance)) {
          all = false;
          break;
        }
      if (all) return true;
    }
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::deque<std::pair<Clock::time_point, std::vector<double>>> recent_;
};


class World {
 public:
  World(std::shared_ptr<cgda::Simulator> sim, WorldOptions options, std::vector<Intervention> interventions,
        const dds::ParticipantOptions& participant_options)
      : sim_(std::move(sim)),
        o_(std::move(options)),
        interventions_(std::move(interventions)),
        participant_(participant_options),
        limits_(sim_->joint_limits()),
        inboxes_(o_.parts.size()) {
    // What this world senses decides which streams exist.
    const cgda::SensorData probe = sim_->sense_sensors();
    if (probe.image && !o_.camera.empty()) {
      image_topic_ = dds::topics::image(o_.robot, o_.camera);
      image_writer_ = std::make_unique<dds::Publisher<msg::Image>>(participant_, image_topic_, dds::Qos::sensor());
    }
    if (probe.wrench && !o_.wrench_sensor.empty()) {
      wrench_topic_ = dds::topics::wrench(o_.robot, o_.wrench_sensor);
      wrench_writer_ =
          std::make_unique<dds::Publisher<msg::Wrench>>(participant_, wrench_topic_, dds::Qos::sensor());
    }
    for (std::size_t p = 0; p < o_.parts.size(); ++p) {
      const Part& part = o_.parts[p];
      state_writers_.push_back(
          std::make_unique<dds::Publisher<msg::JointState>>(participant_, part.state_topic, dds::Qos::sensor()));
      Inbox& inbox = inboxes_[p];
      const auto& names = sim_->joint_names();
      command_readers_.push_back(std::make_unique<dds::Subscriber<msg::JointCommand>>(
          participant_, part.command_topic, dds::Qos::command(),
          [this, &part, &inbox, &names](const dds::Received<msg::JointCommand>& sample) {
            const auto& c = sample.data;
            const std::string refusal = check_command(part, c);
            std::lock_guard lock(inbox.mutex);
            if (!refusal.empty()) {
              ++inbox.refused;
              inbox.last_refusal = fmt::format("command {} on '{}' refused: {}", c.id(), part.command_topic, refusal);
              return;
            }
            inbox.targets.clear();
            for (std::size_t k = 0; k < c.names().size(); ++k) {
              const auto it = std::find(names.begin(), names.end(), c.names()[k]);
              inbox.targets.emplace_back(static_cast<int>(it - names.begin()), c.positions()[k]);
            }
            inbox.events.push_back({dds::to_seconds(c.stamp()),
                                    published_.contains(inbox.targets, c.max_velocity() * MotorExecutions::kStillFor)});
            inbox.id = c.id();
            inbox.max_velocity = c.max_velocity();
            inbox.fresh = true;
            ++inbox.accepted;
          }));
    }
  }

  int domain_id() const { return participant_.domain_id(); }

  std::string describe() const {
    std::string states;
    for (const auto& part : o_.parts) states += (states.empty() ? "" : ", ") + part.state_topic;
    std::string commands;
    for (const auto& part : o_.parts) commands += (commands.empty() ? "" : ", ") + part.command_topic;
    std::string out = fmt::format("serving on DDS domain {}: {} at {} Hz", participant_.domain_id(), states,
                                  o_.state_rate_hz);
    if (wrench_writer_) out += fmt::format(", {} at {} Hz", wrench_topic_, o_.state_rate_hz);
    if (image_writer_) out += fmt::format(", {} at {} Hz (and on arrival)", image_topic_, o_.image_rate_hz);
    out += fmt::format("; following {} at up to {} rad/s", commands, o_.max_velocity);
    if (!interventions_.empty()) out += fmt::format("; {} scripted intervention(s)", interventions_.size());
    return out;
  }

  // Serves until `stop_requested` or `duration_s` (when > 0) has passed.
  void run(double duration_s) {
    start_ = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / o_.state_rate_hz));
    const Seconds image_period(1.0 / o_.image_rate_hz);
    std::vector<double> q = sim_->joint_positions();
    std::vector<double> goal = q;
    std::vector<double> speed(q.size(), o_.max_velocity);
    std::vector<double> next(q.size());
    std::vector<double> velocity(q.size(), 0.0);
    std::vector<unsigned long long> command_id(o_.parts.size(), 0);
    auto last_tick = start_;
    auto last_image = start_ - std::chrono::hours(1);
    auto last_progress = start_;
    MotorExecutions executions;
    Counters window;

    for (auto tick = start_; !stop_requested;) {
      const auto now = Clock::now();
      const double elapsed = Seconds(now - start_).count();
      if (duration_s > 0 && elapsed >= duration_s) break;
      // At most a few periods of motion per tick: a process that was not
      // scheduled for a while does not teleport the arm.
      const double dt = std::min(Seconds(now - last_tick).count(), 4.0 / o_.state_rate_hz);
      last_tick = now;

      // The latest command of each part sets where its joints go and how fast.
      for (std::size_t p = 0; p < o_.parts.size(); ++p) {
        Inbox& inbox = inboxes_[p];
        std::lock_guard lock(inbox.mutex);
        if (!inbox.last_refusal.empty()) {
          if (inbox.refused <= 5 || inbox.refused % 100 == 0)
            std::cerr << fmt::format("[cgda-world] warning: {} ({} refused so far)\n", inbox.last_refusal,
                                     inbox.refused);
          inbox.last_refusal.clear();
        }
        for (const auto& e : inbox.events) executions.command(e, now);
        inbox.events.clear();
        if (!inbox.fresh) continue;
        inbox.fresh = false;
        for (const auto& [i, target] : inbox.targets) {
          const auto& [lo, hi] = limits_[static_cast<std::size_t>(i)];
          goal[static_cast<std::size_t>(i)] = std::clamp(target, lo, hi);
          speed[static_cast<std::size_t>(i)] = std::min(o_.max_velocity, inbox.max_velocity);
        }
        command_id[p] = inbox.id;
      }

      // Interventions: after the k-th motor execution, or at a time (before
      // the arm moves on, so that it applies where the execution ended).
      bool intervened = false;
      for (const int ended = executions.update(now, q == goal, o_.rest_s); steps_ < ended;) {
        ++steps_;
        log_step(elapsed);
        for (auto& iv : interventions_)
          if (!iv.done && iv.after_step && *iv.after_step == steps_)
            intervened |= apply(iv, fmt::format("after motor execution {}", steps_));
      }
      for (auto& iv : interventions_)
        if (!iv.done && iv.at_time_s && elapsed >= *iv.at_time_s)
          intervened |= apply(iv, fmt::format("at {:.3f} s (due at {} s)", elapsed, *iv.at_time_s));
      if (intervened && sim_->joint_positions() != q) {
        // A push moved the arm: it stays where it was pushed until the next command.
        q = sim_->joint_positions();
        goal = q;
      }

      // One small move toward the goal at finite joint speed; the simulator
      // paints (or presses) along it.
      bool moved = false, at_goal = true;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const double d = goal[i] - q[i];
        const double step = speed[i] * dt;
        next[i] = std::abs(d) <= step ? goal[i] : q[i] + std::copysign(step, d);
        if (next[i] != goal[i]) at_goal = false;
        if (next[i] != q[i]) moved = true;
      }
      if (moved) {
        sim_->move(next);
        const auto reached = sim_->joint_positions();
        for (std::size_t i = 0; i < q.size(); ++i) velocity[i] = dt > 0 ? (reached[i] - q[i]) / dt : 0.0;
        q = reached;
      } else {
        std::fill(velocity.begin(), velocity.end(), 0.0);
      }

      // Sensors: the image first, so that a reader that sees the arm arrive
      // already finds the frame of the arrival.
      const bool image_due = image_writer_ && (Seconds(now - last_image) >= image_period || (moved && at_goal) ||
                                               intervened);
      if (image_due || wrench_writer_) {
        cgda::SensorData sensed = sim_->sense_sensors();
        const auto stamp = dds::now_stamp();
        if (image_due && sensed.image) {
          image_.stamp(stamp);
          image_.frame(o_.camera);
          image_.width(static_cast<uint32_t>(sensed.image->width));
          image_.height(static_cast<uint32_t>(sensed.image->height));
          image_.encoding("rgb8");
          image_.data(std::move(sensed.image->rgb));
          if (image_writer_->write(image_)) ++window.images;
          last_image = now;
        }
        if (wrench_writer_ && sensed.wrench) {
          const auto& w = *sensed.wrench;
          msg::Wrench out;
          out.stamp(stamp);
          out.frame(o_.wrench_sensor);
          out.fx(w[0]);
          out.fy(w[1]);
          out.fz(w[2]);
          out.tx(w[3]);
          out.ty(w[4]);
          out.tz(w[5]);
          if (wrench_writer_->write(out)) ++window.wrenches;
        }
      }
      const auto stamp = dds::now_stamp();
      for (std::size_t p = 0; p < o_.parts.size(); ++p) {
        const Part& part = o_.parts[p];
        msg::JointState state;
        state.stamp(stamp);
        state.part(part.name);
        state.names(part.joints);
        std::vector<double> positions, velocities;
        for (int i : part.index) {
          positions.push_back(q[static_cast<std::size_t>(i)]);
          velocities.push_back(velocity[static_cast<std::size_t>(i)]);
        }
        state.positions(std::move(positions));
        state.velocities(std::move(velocities));
        state.command_id(command_id[p]);
        state_writers_[p]->write(state);
      }
      published_.add(now, q);
      ++window.states;

      if (o_.progress_period_s > 0 && Seconds(now - last_progress).count() >= o_.progress_period_s) {
        const double span = Seconds(now - last_progress).count();
        std::cerr << fmt::format("[cgda-world] {:.1f} s: {:.0f} states/s, {:.1f} images/s, {:.0f} wrenches/s, {} "
                                 "commands, {} motor executions{}\n",
                                 elapsed, window.states / span, window.images / span, window.wrenches / span,
                                 commands().first, steps_, features_text());
        total_ += window;
        window = {};
        last_progress = now;
      }

      // Keep the rate; after a stall start afresh rather than burst.
      tick += period;
      if (tick < Clock::now() - 4 * period) tick = Clock::now();
      std::this_thread::sleep_until(tick);
    }
    total_ += window;
    const double span = std::max(1e-9, Seconds(Clock::now() - start_).count());
    std::cerr << fmt::format("[cgda-world] stopped after {:.1f} s: {} joint states a part ({:.1f} Hz), {} images "
                             "({:.1f} Hz), {} wrenches ({:.1f} Hz); {} commands accepted, {} refused; {} motor "
                             "executions{}\n",
                             span, total_.states, total_.states / span, total_.images, total_.images / span,
                             total_.wrenches, total_.wrenches / span, commands().first, commands().second, steps_,
                             features_text());
  }

 private:
  struct Counters {
    long states = 0, images = 0, wrenches = 0;
    Counters& operator+=(const Counters& o) {
      states += o.states;
      images += o.images;
      wrenches += o.wrenches;
      return *this;
    }
  };

  // Commands accepted and refused so far, over every part.
  std::pair<long, long> commands() {
    std::pair<long, long> n{0, 0};
    for (auto& inbox : inboxes_) {
      std::lock_guard lock(inbox.mutex);
      n.first += inbox.accepted;
      n.second += inbox.refused;
    }
    return n;
  }

  std::string features_text() const {
    const auto names = sim_->feature_names();
    std::vector<double> values(names.size());
    sim_->features(values);
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) out += fmt::format("{}{} {:.4g}", out.empty() ? "; " : ", ", names[i], values[i]);
    return out;
  }

  void log_step(double elapsed) const {
    std::cerr << fmt::format("[cgda-world] motor execution {} over at {:.3f} s{}\n", steps_, elapsed, features_text());
  }

  bool apply(Intervention& iv, const std::string& when) {
    sim_->intervene(iv.what, iv.params);
    iv.done = true;
    std::cerr << fmt::format("[cgda-world] intervention \"{}\" {} ({}){}\n", iv.what, when, iv.where, features_text());
    return true;
  }

  std::shared_ptr<cgda::Simulator> sim_;
  WorldOptions o_;
  std::vector<Intervention> interventions_;
  dds::Participant participant_;
  std::vector<std::pair<double, double>> limits_;
  std::vector<Inbox> inboxes_;
  PublishedPositions published_;  // before the readers, which use it
  std::vector<std::unique_ptr<dds::Publisher<msg::JointState>>> state_writers_;
  std::vector<std::unique_ptr<dds::Subscriber<msg::JointCommand>>> command_readers_;
  std::string image_topic_;
  std::unique_ptr<dds::Publisher<msg::Image>> image_writer_;
  std::string wrench_topic_;
  std::unique_ptr<dds::Publisher<msg::Wrench>> wrench_writer_;
  msg::Image image_;  // reused: a frame's buffer is not reallocated each time
  Clock::time_point start_;
  int steps_ = 0;
  Counters total_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The robot side of a CGDA run over DDS, for a machine with no robot: serves a simulated\n"
      "world (the [simulator] plugin of the config, e.g. simbody) on the topics of the real TEO\n"
      "(docs/topics.md): joint states, wrench and camera images, and moves the arm toward each\n"
      "joint command at a finite joint speed, so that the world follows the whole path. Scripted\n"
      "interventions ([[interventions]]) change the world mid-run, as a person would.\n"
      "Run the host against it with a config whose [robot] plugin is \"teo\".",
      "cgda-world"};
  std::string config_file;
  double duration_s = 0;
  std::vector<std::string> overrides;
  app.add_option("--config", config_file, "The world config (TOML), e.g. configs/paint-world.toml")->required();
  app.add_option("--duration", duration_s, "Stop after S seconds (default: run until SIGINT or SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--set", overrides,
                 "KEY=VALUE: override or add a config key (VALUE in TOML syntax), e.g.\n"
                 "--set robot.max_velocity=3; repeatable")
      ->allow_extra_args(false);
  app.footer(
      "Progress (rates, motor executions, interventions) goes to stderr. The DDS domain is the\n"
      "config's [dds] domain, else CGDA_DOMAIN, else 0; the participant is localhost-only unless\n"
      "[dds] says otherwise. Exit status: 0 stopped by --duration or a signal; 1 the world failed;\n"
      "2 the config or the command line is wrong.\n"
      "Example: cgda-world --config configs/paint-world.toml &\n"
      "         cgda-host --config configs/paint-teo.toml");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cgda-world: error: " << e.what() << " (run with --help for usage)\n";
    return kConfigError;
  }

  std::unique_ptr<World> world;
  try {
    cgda::Config config = cgda::Config::load(config_file);
    for (const auto& assignment : overrides) {
      const std::size_t eq = assignment.find('=');
      if (eq == std::string::npos || eq == 0)
        throw cgda::Error(fmt::format("--set {}: expected KEY=VALUE (e.g. --set robot.max_velocity=3), found no '='",
                                      assignment));
      config.set(assignment.substr(0, eq), assignment.substr(eq + 1));
    }
    const cgda::PluginLoader loader(cgda::plugin_search_paths(config));
    const cgda::Config sim_table = config.section("simulator");
    const std::string plugin = sim_table.get_string("plugin");
    if (plugin.empty()) sim_table.fail("plugin", "expected a simulator plugin name, found an empty string");
    std::shared_ptr<cgda::Simulator> sim = loader.create<cgda::Simulator>(plugin, sim_table);
    WorldOptions options = read_options(config.section("robot"), *sim);
    std::vector<Intervention> interventions = read_interventions(config);
    // A dry run of each intervention on a clone: a misspelt name or key
    // fails now, not mid-run (as the simulated robot does).
    for (const auto& iv : interventions) {
      const auto probe = sim->clone();
      try {
        probe->intervene(iv.what, iv.params);
      } catch (const cgda::Error& e) {
        throw cgda::Error(fmt::format("{}: intervention \"{}\": {}", iv.where, iv.what, e.what()));
      }
    }
    dds::ParticipantOptions participant;
    if (auto table = config.optional_section("dds")) participant = dds::ParticipantOptions::from_config(*table);
    if (participant.name == "cgda") participant.name = "cgda_world";
    config.check_all_used();
    world = std::make_unique<World>(std::move(sim), std::move(options), std::move(interventions), participant);
  } catch (const std::exception& e) {
    std::cerr << "cgda-world: error: " << e.what() << "\n";
    return kConfigError;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cerr << "[cgda-world] " << world->describe() << std::endl;
  try {
    world->run(duration_s);
  } catch (const std::exception& e) {
    std::cerr << "cgda-world: error: " << e.what() << "\n";
    return kRunFailed;
  }
  return 0;
}
