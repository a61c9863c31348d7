#include "cgda/dds/world_server.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/dds/publisher.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/robot_table.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"
#include "cgda/host.h"
#include "cgda/intervention.h"
#include "cgda/plugin.h"
#include "cgda/simulator.h"
#include "ros2_world.h"
#include "world_commands.h"
#include "world_hold.h"
#include "world_options.h"
#include "world_state_writer.h"
#include "world_streams.h"

namespace cgda::dds {

namespace {

using world::Clock;
using world::CommandEvent;
using world::Inbox;
using world::MotorExecutions;
using world::PublishedPositions;
using world::Seconds;
using world::check_command;
using world::check_command_id;
using world::Counters;
using world::Part;
using world::WorldOptions;

}  // namespace

// ------------------------------------------------------------------- world

struct WorldServer::Impl {
  Impl(std::shared_ptr<Simulator> sim, WorldOptions options, std::vector<Intervention> interventions,
       const ParticipantOptions& participant_options, std::ostream& log, double duration_s)
      : sim_(std::move(sim)),
        o_(std::move(options)),
        interventions_(std::move(interventions)),
        log_(log),
        duration_s_(duration_s),
        participant_(participant_options),
        limits_(sim_->joint_limits()),
        inboxes_(o_.parts.size()),
        hold_(participant_, o_.link.robot, o_.max_acceleration, log_) {
    for (std::size_t p = 0; p < o_.parts.size(); ++p) {
      const RobotPart& part = o_.parts[p].link;
      Inbox& inbox = inboxes_[p];
      const auto& names = sim_->joint_names();
      // Commands from one controller (the reader pins its writer; another
      // writer's commands are dropped and counted as refused), with a
      // liveliness lease: a controller that dies is noticed (tick() holds).
      command_readers_.push_back(std::make_unique<Subscriber<msg::JointCommand>>(
          participant_, part.command_topic, Qos::command().from_one_writer(),
          [this, &part, &inbox, &names](const Received<msg::JointCommand>& sample) {
            const std::string estop =
                hold_.estop_engaged()
                    ? "the e-stop is engaged (" + o_.link.robot + "/estop); a release (engaged = false) ends it"
                    : std::string();
            inbox.take(part, names, sample.data, sample.writer, published_, estop);
          }));
    }
    for (const auto& reader : command_readers_) hold_.watch(*reader, "its commands are refused");
  }

  std::string describe() const {
    std::string states;
    for (const auto& part : o_.parts) states += (states.empty() ? "" : ", ") + part.link.state_topic;
    std::string commands;
    for (const auto& part : o_.parts) commands += (commands.empty() ? "" : ", ") + part.link.command_topic;
    std::string out =
        fmt::format("serving on DDS domain {}: {} at {} Hz", participant_.domain_id(), states, o_.state_rate_hz);
    if (streams_.has_wrench()) out += fmt::format(", {} at {} Hz", o_.link.wrench_topic, o_.state_rate_hz);
    if (streams_.has_image()) out += fmt::format(", {} at {} Hz (and on arrival)", o_.link.image_topic, o_.image_rate_hz);
    out += fmt::format("; following {} at up to {} rad/s, {} rad/s^2; holding on {} or a lost controller", commands,
                       o_.max_velocity, o_.max_acceleration, hold_.estop_topic());
    if (ros2_) out += ros2_->describe();
    if (!interventions_.empty()) out += fmt::format("; {} scripted intervention(s)", interventions_.size());
    return out;
  }

  // The loop's state starts at the first tick, so that a world made long
  // before it runs neither counts that time nor moves for it.
  void begin(Clock::time_point now) {
    start_ = now;
    q_ = sim_->joint_positions();
    goal_ = q_;
    speed_.assign(q_.size(), o_.max_velocity);
    next_.assign(q_.size(), 0.0);
    velocity_.assign(q_.size(), 0.0);
    command_id_.assign(o_.parts.size(), 0);
    controllers_.assign(o_.parts.size(), {});
    last_tick_ = now;
    last_image_ = now - std::chrono::hours(1);
    last_progress_ = now;
    begun_ = true;
  }

  // One period: take the latest commands, apply interventions that are due,
  // one small move toward the goal, publish sensors and joint states.
  void tick(Clock::time_point now) {
    std::lock_guard sim_lock(sim_mutex_);
    if (!begun_) begin(now);
    const double elapsed = Seconds(now - start_).count();
    // At most a few periods of motion per tick: a process that was not
    // scheduled for a while does not teleport the arm.
    const double dt = std::min(Seconds(now - last_tick_).count(), 4.0 / o_.state_rate_hz);
    last_tick_ = now;
    TickPhases phases;

    // A lost controller or the e-stop: brake to a stop and hold, and the
    // ROS 2 trajectory that was cut off is not resumed.
    if (hold_.check(now, elapsed, q_, velocity_, limits_, goal_) && ros2_) ros2_->abandon();

    // The latest command of each part sets where its joints go and how fast.
    for (std::size_t p = 0; p < o_.parts.size(); ++p) {
      Inbox& inbox = inboxes_[p];
      const auto controller = command_readers_[p]->pinned_writer();
      std::lock_guard lock(inbox.mutex);
      if (!inbox.last_refusal.empty()) {
        if (inbox.refused <= 5 || inbox.refused % 100 == 0)
          log_ << fmt::format("[cgda-world] warning: {} ({} refused so far)\n", inbox.last_refusal, inbox.refused);
        inbox.last_refusal.clear();
      }
      for (const auto& e : inbox.events) executions_.command(e, now);
      inbox.events.clear();
      if (!inbox.fresh) continue;
      inbox.fresh = false;
      // From the live controller only: a command its writer sent just
      // before it was lost (this tick) is not obeyed.
      if (!controller || inbox.writer != controller || hold_.estop_engaged()) continue;
      hold_.release(elapsed, fmt::format("command {} on '{}'", inbox.id, o_.parts[p].link.command_topic));
      for (const auto& [i, target] : inbox.targets) {
        const auto& [lo, hi] = limits_[static_cast<std::size_t>(i)];
        goal_[static_cast<std::size_t>(i)] = std::clamp(target, lo, hi);
        speed_[static_cast<std::size_t>(i)] = std::min(o_.max_velocity, inbox.max_velocity);
      }
      command_id_[p] = inbox.id;
    }
    // ROS 2 trajectories are obeyed only while the e-stop is released, from
    // the live controller.
    if (ros2_ && !hold_.estop_engaged() && ros2_->steer(now, q_, goal_, speed_, o_.max_velocity, log_)) {
      hold_.release(elapsed, fmt::format("trajectory on '{}'", ros2_->reader().topic()));
    }

    // Interventions: after the k-th motor execution, or at a time (before
    // the arm moves on, so that it applies where the execution ended).
    // A move is named by the host's number where its commands carry one
    // (MotorExecutions), and after_step = k means after the host's move k.
    bool intervened = false;
    std::vector<int> ended = executions_.update(now, q_ == goal_, o_.rest_s);
    if (ros2_)
      for (int n = ros2_->motor_executions(now, q_ == goal_, o_.rest_s); ros2_steps_ < n;) ended.push_back(++ros2_steps_);
    for (const int move : ended) {
      ++steps_;
      log_ << fmt::format("[cgda-world] motor execution {} over at {:.3f} s{}\n", move, elapsed, features_text());
      for (auto& iv : interventions_)
        if (!iv.done && iv.after_step && *iv.after_step == move)
          intervened |= apply(iv, fmt::format("after motor execution {}", move));
    }
    for (auto& iv : interventions_)
      if (!iv.done && iv.at_time_s && elapsed >= *iv.at_time_s)
        intervened |= apply(iv, fmt::format("at {:.3f} s (due at {} s)", elapsed, *iv.at_time_s));
    if (intervened && sim_->joint_positions() != q_) {
      // A push moved the arm: it stays where it was pushed until the next command.
      q_ = sim_->joint_positions();
      goal_ = q_;
      std::fill(velocity_.begin(), velocity_.end(), 0.0);
    }

    phases.steered = Clock::now();
    // One small move toward the goal at finite joint speed and
    // acceleration; the simulator paints (or presses) along it.
    bool moved = false, at_goal = true;
    for (std::size_t i = 0; i < q_.size(); ++i) {
      next_[i] = world::follow(q_[i], velocity_[i], goal_[i], speed_[i], o_.max_acceleration, dt).first;
      if (next_[i] != goal_[i]) at_goal = false;
      if (next_[i] != q_[i]) moved = true;
    }
    hold_.after_move(now, moved);
    if (moved) {
      sim_->move(next_);
      const auto reached = sim_->joint_positions();
      for (std::size_t i = 0; i < q_.size(); ++i) velocity_[i] = dt > 0 ? (reached[i] - q_[i]) / dt : 0.0;
      q_ = reached;
    } else {
      std::fill(velocity_.begin(), velocity_.end(), 0.0);
    }

    // Sensors: the image first, so that a reader that sees the arm arrive
    // already finds the frame of the arrival.
    const bool image_due =
        streams_.has_image() && (Seconds(now - last_image_) >= image_period() || (moved && at_goal) || intervened);
    phases.moved = Clock::now();
    phases.sensed = streams_.publish_sensors(*sim_, image_due, ros2_.get(), window_);
    if (image_due) last_image_ = now;
    streams_.publish_states(now_stamp(), q_, velocity_, command_id_,
                            [this](std::size_t p) -> const std::string& { return controller_text(p); },
                            hold_.estop_refusal(), ros2_.get(), window_);
    world_state_.tick(*sim_, moved || intervened, now);
    published_.add(now, q_);
    ++ticks_;
    warn_if_stalled(now, elapsed, phases);

    if (o_.progress_period_s > 0 && Seconds(now - last_progress_).count() >= o_.progress_period_s) {
      const double span = Seconds(now - last_progress_).count();
      log_ << fmt::format("[cgda-world] {:.1f} s: {:.0f} states/s, {:.1f} images/s, {:.0f} wrenches/s, {} "
                          "commands, {} motor executions{}\n",
                          elapsed, static_cast<double>(window_.states) / span,
                          static_cast<double>(window_.images) / span, static_cast<double>(window_.wrenches) / span,
                          commands().first, steps_, features_text());
      total_ += window_;
      window_ = {};
      last_progress_ = now;
    }
  }

  // The command writer part `p` follows, worded once per pin (and again
  // until discovery gave its participant's name), for the states'
  // `controller`.
  const std::string& controller_text(std::size_t p) {
    const auto pinned = command_readers_[p]->pinned_writer();
    auto& [id, text] = controllers_[p];
    if (pinned != id || (pinned && text.find("(participant") == std::string::npos)) {
      id = pinned;
      text = pinned ? command_readers_[p]->describe_writer(*pinned) : std::string();
    }
    return text;
  }

  // When each part of a tick ended: a tick far longer than its period
  // (the arm not driven, and a lost controller not seen, meanwhile) is
  // named with the part that took the time.
  struct TickPhases {
    Clock::time_point steered, moved, sensed;
  };
  void warn_if_stalled(Clock::time_point began, double elapsed_s, const TickPhases& p) {
    const auto ended = Clock::now();
    const Seconds took = ended - began;
    if (took.count() < std::max(0.25, 10.0 / o_.state_rate_hz)) return;
    const auto part = [](Clock::time_point from, Clock::time_point to) { return Seconds(to - from).count(); };
    log_ << fmt::format("[cgda-world] warning: a tick took {:.3f} s at {:.3f} s (commands and interventions {:.3f} s, "
                        "motion {:.3f} s, sensing {:.3f} s, publishing {:.3f} s); the arm was not driven meanwhile\n",
                        took.count(), elapsed_s, part(began, p.steered), part(p.steered, p.moved),
                        part(p.moved, p.sensed), part(p.sensed, ended));
  }

  // The summary line run() ends with.
  void log_summary() {
    std::lock_guard sim_lock(sim_mutex_);
    const Counters all = totals();
    const double span = std::max(1e-9, begun_ ? Seconds(Clock::now() - start_).count() : 0.0);
    const auto [accepted, refused] = commands();
    log_ << fmt::format("[cgda-world] stopped after {:.1f} s: {} joint states a part ({:.1f} Hz), {} images "
                        "({:.1f} Hz), {} wrenches ({:.1f} Hz); {} commands accepted, {} refused; {} motor "
                        "executions{}\n",
                        span, all.states, static_cast<double>(all.states) / span, all.images,
                        static_cast<double>(all.images) / span, all.wrenches,
                        static_cast<double>(all.wrenches) / span, accepted, refused, steps_, features_text());
    log_.flush();
  }

  WorldStats stats() {
    std::lock_guard sim_lock(sim_mutex_);
    const Counters all = totals();
    WorldStats s;
    s.holds = hold_.holds();
    s.holding = hold_.holding();
    s.ticks = ticks_;
    s.images = all.images;
    s.wrenches = all.wrenches;
    std::tie(s.commands_accepted, s.commands_refused) = commands();
    s.motor_executions = steps_;
    s.interventions = static_cast<int>(
        std::count_if(interventions_.begin(), interventions_.end(), [](const Intervention& iv) { return iv.done; }));
    s.elapsed_s = begun_ ? Seconds(last_tick_ - start_).count() : 0.0;
    return s;
  }

  Seconds image_period() const { return Seconds(1.0 / o_.image_rate_hz); }
  Clock::duration state_period() const {
    return std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / o_.state_rate_hz));
  }

  Counters totals() const {
    Counters all = total_;
    all += window_;
    return all;
  }

  // Commands accepted and refused so far, over every part.
  // (A second controller's commands count as refused.)
  std::pair<std::int64_t, std::int64_t> commands() {
    std::pair<std::int64_t, std::int64_t> n{0, 0};
    for (std::size_t p = 0; p < inboxes_.size(); ++p) {
      auto& inbox = inboxes_[p];
      std::lock_guard lock(inbox.mutex);
      n.first += inbox.accepted;
      n.second += inbox.refused + static_cast<std::int64_t>(command_readers_[p]->foreign_samples());
    }
    if (ros2_) {
      const auto [accepted, refused] = ros2_->commands();
      n.first += accepted;
      n.second += refused;
    }
    return n;
  }

  std::string features_text() const {
    const auto names = sim_->feature_names();
    std::vector<double> values(names.size());
    sim_->features(values);
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i)
      out += fmt::format("{}{} {:.4g}", out.empty() ? "; " : ", ", names[i], values[i]);
    return out;
  }

  bool apply(Intervention& iv, const std::string& when) {
    sim_->intervene(iv.what, iv.params);
    iv.done = true;
    log_ << fmt::format("[cgda-world] intervention \"{}\" {} ({}){}\n", iv.what, when, iv.where, features_text());
    return true;
  }

  std::shared_ptr<Simulator> sim_;
  WorldOptions o_;
  std::vector<Intervention> interventions_;
  std::ostream& log_;
  double duration_s_;
  Participant participant_;
  std::vector<std::pair<double, double>> limits_;
  std::vector<Inbox> inboxes_;
  PublishedPositions published_;  // before the readers, which use it
  // The e-stop and the watch on the controllers (before the readers).
  world::Hold hold_;
  world::WorldStateWriter world_state_{participant_, o_.link.robot};
  world::Streams streams_{participant_, o_, *sim_};
  std::vector<std::unique_ptr<Subscriber<msg::JointCommand>>> command_readers_;

  // The loop (tick()), guarded by sim_mutex_ with the simulator: the
  // queries read them from other threads.
  mutable std::mutex sim_mutex_;
  bool begun_ = false;
  Clock::time_point start_, last_tick_, last_image_, last_progress_;
  std::vector<double> q_, goal_, speed_, next_, velocity_;
  std::vector<unsigned long long> command_id_;
  std::vector<std::pair<std::optional<detail::WriterId>, std::string>> controllers_;  // controller_text()'s
  MotorExecutions executions_;
  Counters window_;  // since the last progress line
  Counters total_;   // before it
  std::int64_t ticks_ = 0;
  int steps_ = 0;       // motor executions over, every controller's
  int ros2_steps_ = 0;  // of them, ROS 2 trajectories

  std::atomic<bool> stop_requested_{false};
  static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be async-signal-safe");
  std::thread thread_;
  std::exception_ptr thread_error_;
  // The ROS 2 side ([robot.ros2], ros2_world.h), when configured; made
  // after the rest, gone first.
  std::unique_ptr<world::Ros2World> ros2_;
};

WorldServer::WorldServer(Config config, WorldServerOptions options) {
  const PluginLoader loader(plugin_search_paths(config));
  const Config sim_table = config.section("simulator");
  const std::string plugin = sim_table.get_string("plugin");
  if (plugin.empty()) sim_table.fail("plugin", "expected a simulator plugin name, found an empty string");
  std::shared_ptr<Simulator> sim = loader.create<Simulator>(plugin, sim_table);
  WorldOptions world = WorldOptions::read(config.section("robot"), *sim);
  std::optional<world::Ros2Options> ros2;
  // The world publishes a wrench when it senses one and has a topic for it (world::Streams).
  const bool wrench = sim->provides().wrench && !world.link.wrench_topic.empty();
  if (auto table = config.section("robot").optional_section("ros2"))
    ros2 = world::Ros2Options::from_config(*table, wrench);
  std::vector<Intervention> interventions = read_interventions(config);
  // A dry run of each intervention on a clone: a misspelt name or key
  // fails now, not mid-run (as the simulated robot does).
  for (const auto& iv : interventions) {
    const auto probe = sim->clone();
    try {
      probe->intervene(iv.what, iv.params);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: intervention \"{}\": {}", iv.where, iv.what, e.what()));
    }
  }
  // [dds] is read (and checked) even when the caller brings its own participant.
  ParticipantOptions participant;
  if (auto table = config.optional_section("dds")) participant = ParticipantOptions::from_config(*table);
  if (options.participant) participant = *options.participant;
  if (options.domain_id) participant.domain_id = options.domain_id;
  if (participant.name == "cgda") participant.name = "cgda_world";
  // Playing a ROS 2 robot, the world also honours ROS_DOMAIN_ID (after CGDA_DOMAIN).
  if (ros2) participant.domain_id = ros2::resolve_domain_id(participant.domain_id);
  config.check_all_used();
  impl_ = std::make_unique<Impl>(std::move(sim), std::move(world), std::move(interventions), participant,
                                 options.log ? *options.log : std::cerr, options.duration_s);
  if (ros2)
    impl_->ros2_ = std::make_unique<world::Ros2World>(impl_->participant_, std::move(*ros2), impl_->sim_->joint_names(),
                                                      impl_->limits_, impl_->streams_.has_wrench(),
                                                      impl_->streams_.has_image());
  if (impl_->ros2_) impl_->hold_.watch(impl_->ros2_->reader(), "its trajectories are refused");
}

WorldServer::~WorldServer() {
  if (impl_->thread_.joinable()) {
    request_stop();
    impl_->thread_.join();
  }
}

std::string WorldServer::describe() const { return impl_->describe(); }
int WorldServer::domain_id() const { return impl_->participant_.domain_id(); }

void WorldServer::run(std::int64_t max_ticks) {
  Impl& w = *impl_;
  const auto period = w.state_period();
  auto next_tick = Clock::now();
  for (std::int64_t n = 0; !w.stop_requested_.exchange(false);) {
    const auto now = Clock::now();
    if (w.duration_s_ > 0 && w.begun_ && Seconds(now - w.start_).count() >= w.duration_s_) break;
    w.tick(now);
    if (max_ticks > 0 && ++n >= max_ticks) break;
    // Keep the rate; after a stall start afresh rather than burst.
    next_tick += period;
    if (next_tick < Clock::now() - 4 * period) next_tick = Clock::now();
    std::this_thread::sleep_until(next_tick);
  }
  w.log_summary();
}

void WorldServer::request_stop() noexcept { impl_->stop_requested_.store(true); }

void WorldServer::start() {
  require(!impl_->thread_.joinable(), "WorldServer::start(): the world is already running; stop() it first");
  impl_->stop_requested_ = false;
  impl_->thread_error_ = nullptr;
  impl_->thread_ = std::thread([this] {
    try {
      run();
    } catch (...) {
      impl_->thread_error_ = std::current_exception();
    }
  });
}

void WorldServer::stop() {
  if (!impl_->thread_.joinable()) return;
  request_stop();
  impl_->thread_.join();
  if (impl_->thread_error_) std::rethrow_exception(std::exchange(impl_->thread_error_, nullptr));
}

WorldStats WorldServer::stats() const { return impl_->stats(); }

const std::vector<std::string>& WorldServer::joint_names() const { return impl_->sim_->joint_names(); }

std::vector<double> WorldServer::joint_positions() const {
  std::lock_guard lock(impl_->sim_mutex_);
  return impl_->sim_->joint_positions();
}

std::vector<std::string> WorldServer::feature_names() const {
  std::lock_guard lock(impl_->sim_mutex_);
  return impl_->sim_->feature_names();
}

std::vector<double> WorldServer::features() const {
  std::lock_guard lock(impl_->sim_mutex_);
  std::vector<double> out(impl_->sim_->feature_names().size());
  impl_->sim_->features(out);
  return out;
}

}  // namespace cgda::dds
