// The [robot] table of a DDS run, as both sides read it: the robot's name,
// its body parts (each with its joints, state and command topics), the
// wrench sensor and the camera (docs/topics.md). The dds_robot driver (and
// teo, the same with TEO's settings), cgda-world, cgda-record and
// cgda-view --live read these keys through RobotLink::from_config, so that
// one config means the same streams to all of them; each then reads its own
// extra keys (rates, timeouts, joint limits) from the same table.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgda/config.h"

namespace cgda::dds {

// One [[robot.parts]] table.
struct RobotPart {
  std::string name;                 // topic segment, e.g. "rightArm"
  std::vector<std::string> joints;  // the order of the part's states and commands
  std::string state_topic;          // ROBOT/PART/state
  std::string command_topic;        // ROBOT/PART/command
  Config table;                     // where the part came from: for the reader's own keys (lower, upper)
};

struct RobotLink {
  std::string robot;             // first topic segment
  std::vector<RobotPart> parts;  // at least one; no joint in two parts
  std::string wrench_sensor;     // empty: no wrench stream
  std::string camera;            // empty: no camera stream
  std::string wrench_topic;      // ROBOT/SENSOR/wrench, empty without a sensor
  std::string image_topic;       // ROBOT/CAMERA/rgb, empty without a camera

  // Defaults of the keys whose default differs between readers: the robot
  // side (cgda-world) publishes what its world senses under TEO's names;
  // the host side reads only the streams it is told about, and the robot's
  // name only where its robot plugin gives one (of_plugin()).
  struct Defaults {
    std::string robot;  // empty: `name` is required
    std::string wrench_sensor;
    std::string camera;
  };

  // The host-side defaults of the robot plugins that drive a robot over
  // these topics, by their [robot] `plugin`: "dds_robot", any robot, has
  // none (`name` is required); "teo" is the same driver with TEO's name,
  // "teo". nullopt for any other plugin (one on other topics, e.g. "ros2").
  // The plugins and the tools that follow their streams (cgda-record,
  // cgda-view --live) take the defaults from here, so that they agree.
  static std::optional<Defaults> of_plugin(std::string_view plugin);

  // Reads name, wrench, camera and [[parts]] {name, joints} of a [robot]
  // table. Every topic segment is checked; a missing name (when `defaults`
  // has none), a missing or empty parts list, an empty joint list, a part
  // listed twice or a joint in two parts is a cgda::Error naming the file,
  // line and key.
  static RobotLink from_config(const Config& robot, const Defaults& defaults = {});

  // Every part's joints, parts in config order.
  std::vector<std::string> joint_names() const;
};

}  // namespace cgda::dds
