// world_options.h: the [robot] table of the robot-side world.
#include "world_options.h"

#include <algorithm>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace cgda::dds::world {

WorldOptions WorldOptions::read(const Config& robot, const Simulator& world) {
  WorldOptions o;
  o.max_velocity = robot.get_number("max_velocity", o.max_velocity, 1e-3, 100.0);
  o.max_acceleration = robot.get_number("max_acceleration", o.max_acceleration, 1e-2, 10000.0);
  o.state_rate_hz = robot.get_number("state_rate_hz", o.state_rate_hz, 1.0, 2000.0);
  o.image_rate_hz = robot.get_number("image_rate_hz", o.image_rate_hz, 0.1, 200.0);
  o.rest_s = robot.get_number("rest_s", o.rest_s, 1e-3, 60.0);
  o.progress_period_s = robot.get_number("progress_period_s", o.progress_period_s, 0.0, 3600.0);

  const auto& sim_joints = world.joint_names();
  // Said before RobotLink would, with what the parts are for here.
  if (!robot.has("parts"))
    robot.fail("parts", fmt::format("expected [[robot.parts]] tables (name, joints) covering the world's joints "
                                    "({}), found none",
                                    fmt::join(sim_joints, ", ")));
  // The world, a stand-in for TEO, publishes what it senses under TEO's
  // names unless told otherwise (the shipped world configs say them).
  o.link = RobotLink::from_config(robot, {.robot = "teo", .wrench_sensor = "jr3", .camera = "camera"});
  for (const auto& linked : o.link.parts) {
    Part part{linked, {}};
    for (const auto& joint : linked.joints) {
      const auto it = std::find(sim_joints.begin(), sim_joints.end(), joint);
      if (it == sim_joints.end())
        linked.table.fail("joints", fmt::format("joint '{}' is not a joint of the world; its joints: {}", joint,
                                                fmt::join(sim_joints, ", ")));
      part.index.push_back(static_cast<int>(it - sim_joints.begin()));
    }
    o.parts.push_back(std::move(part));
  }
  return o;
}

}  // namespace cgda::dds::world
