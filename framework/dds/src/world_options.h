// Private to cgda_dds: the [robot] table of the robot-side world
// (WorldServer): its DDS link, the body parts with their joints' places in
// the simulator, and the rates and limits of the motion it plays.
#pragma once

#include <vector>

#include "cgda/config.h"
#include "cgda/dds/robot_table.h"
#include "cgda/simulator.h"

namespace cgda::dds::world {

struct Part {
  RobotPart link;          // name, joints, topics
  std::vector<int> index;  // of each joint in the simulator's joint vector
};

// The [robot] table: what the world looks like from DDS.
struct WorldOptions {
  RobotLink link;
  std::vector<Part> parts;
  double max_velocity = 2.0;   // [rad/s]: the fastest any joint follows a command
  // [rad/s^2]: the fastest any joint's speed changes, also when it holds
  // (from 2 rad/s: stopped in 0.1 s, 0.1 rad on).
  double max_acceleration = 20.0;
  double state_rate_hz = 200;  // joint states (and wrench)
  double image_rate_hz = 15;   // camera frames when nothing moves
  // The last motor execution of a run is over once the arm has been at its
  // last command for rest_s (see MotorExecutions).
  double rest_s = 0.1;
  double progress_period_s = 5;  // a progress line every so often (0: none)

  // Reads `robot` against the world's joints: every part's joint must be
  // one of them (an error names the table, the key and the joints).
  static WorldOptions read(const Config& robot, const Simulator& world);
};

}  // namespace cgda::dds::world
