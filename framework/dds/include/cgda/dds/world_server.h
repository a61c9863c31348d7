// WorldServer: the robot side of a DDS run on a machine with no robot (what
// cgda-world runs). It serves a simulator world (the config's [simulator]
// plugin, e.g. simbody) on the topics of the real TEO (docs/topics.md), as
// the dds_robot driver (teo) expects them:
//   ROBOT/PART/state    joint states of every body part, at state_rate_hz
//   ROBOT/SENSOR/wrench the wrist wrench, at state_rate_hz (worlds that sense one)
//   ROBOT/CAMERA/rgb    the camera image, at image_rate_hz and whenever the
//                       arm arrives at a commanded position (worlds with a camera)
//   ROBOT/PART/command  read: the arm moves toward the latest command at a
//                       finite joint speed and acceleration, in small
//                       Simulator::move() steps, so that the world follows
//                       the path (the brush paints every cell it sweeps,
//                       contact changes on the way). Commands come from one
//                       controller (the first writer; another's are
//                       refused), with ids that strictly increase.
//   ROBOT/estop         read: engaged, every joint stops and holds.
// The world holds (stops at max_acceleration and stays) when its controller
// goes away or loses its liveliness (the command writers' lease,
// cgda::dds::kCommandLease_s) and on the e-stop, until a new command
// (docs/dds.md "The robot-side contract").
// With a [robot.ros2] table the world also plays a ros2_control robot on
// ROS 2's topics and types (docs/ros2.md): /joint_states, WrenchStamped,
// Image, and JointTrajectory followed point by point.
// Scripted interventions (a person painting cells, moving the board,
// pushing the arm) are those of the simulated robot: [[interventions]] with
// after_step or at_time_s, what, and the intervention's keys.
// A library so that tests drive a world in-process, tick by tick.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/dds/participant.h"

namespace cgda::dds {

struct WorldServerOptions {
  // The DDS participant; unset: the config's [dds] table (else the
  // defaults: localhost only). Named "cgda_world" unless it has a name.
  std::optional<ParticipantOptions> participant;
  // Overrides the participant's domain (unset: as the participant says).
  std::optional<int> domain_id;
  // run() returns after this long since its first tick [s] (0: no bound).
  double duration_s = 0;
  // Progress, warnings and interventions, one "[cgda-world] ..." line each
  // (nullptr: std::cerr). Written by the thread that runs the world.
  std::ostream* log = nullptr;
};

// What the world has done so far (cumulative since the first tick).
struct WorldStats {
  std::int64_t ticks = 0;
  std::int64_t images = 0;    // camera frames written
  std::int64_t wrenches = 0;  // wrench samples written
  std::int64_t commands_accepted = 0;
  std::int64_t commands_refused = 0;
  int motor_executions = 0;  // ended, as counted from the command stream
  int interventions = 0;     // applied
  int holds = 0;             // times the world began to hold (a lost controller, the e-stop)
  bool holding = false;      // holding now (until a new command)
  double elapsed_s = 0;      // since the first tick
};

class WorldServer {
 public:
  // Loads the [simulator] plugin, reads [robot] (cgda::dds::RobotLink plus
  // max_velocity, max_acceleration, state_rate_hz, image_rate_hz, rest_s, progress_period_s;
  // every part's joints must be the world's), [[interventions]] (each tried
  // on a clone of the world, so that a misspelt one fails now), [dds] and
  // [plugins], checks that no key is unknown, and creates the DDS writers
  // and readers. Config errors are a cgda::Error naming file, line and key.
  explicit WorldServer(Config config, WorldServerOptions options = {});
  ~WorldServer();  // stop()s a started world
  WorldServer(const WorldServer&) = delete;
  WorldServer& operator=(const WorldServer&) = delete;

  // One line: the topics served, their rates, the joint speed, interventions.
  std::string describe() const;
  int domain_id() const;

  // Serves in the calling thread until request_stop(), duration_s, or
  // `max_ticks` ticks of this call (0: no bound), at state_rate_hz; logs a
  // summary line when it returns. Called again, it goes on where it left.
  // A simulator failure is a cgda::Error.
  void run(std::int64_t max_ticks = 0);
  // Asks run() to return at its next tick. Async-signal-safe (one atomic
  // store), so a signal handler may call it.
  void request_stop() noexcept;

  // run() in a thread of its own; stop() asks it to return, waits, and
  // rethrows what run() threw.
  void start();
  void stop();

  // Snapshots taken after each tick; safe while the world runs.
  WorldStats stats() const;
  const std::vector<std::string>& joint_names() const;  // the simulator's order
  std::vector<double> joint_positions() const;          // where the world's arm is [rad]
  std::vector<std::string> feature_names() const;
  std::vector<double> features() const;  // the simulator's feature values

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::dds
