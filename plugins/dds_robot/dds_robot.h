// Robot plugin "dds_robot": any robot over cgda's DDS topics
// (docs/topics.md); robot plugin "teo" is the same driver with TEO's
// settings (Preset::teo()).
// Motor execution streams a velocity-limited joint-space path as
// JointCommands per body part (ROBOT/PART/command) and returns once the
// joint states (ROBOT/PART/state) are within a tolerance of the target;
// sensor perception reads the latest joint states, the wrist wrench
// (ROBOT/SENSOR/wrench) and the camera (ROBOT/CAMERA/rgb).
// Never sends a position outside the configured joint limits nor a path
// faster than max_velocity; a state stream that goes quiet (or never
// starts) is a cgda::Error naming its topic.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/robot_table.h"
#include "cgda/options.h"
#include "cgda/robot.h"

namespace cgda::dds_robot {

struct BodyPart {
  std::string name;                 // e.g. "rightArm": topic segment
  std::vector<std::string> joints;  // joint names, the robot's order for this part
  std::vector<double> lower;        // joint limits [rad], one per joint
  std::vector<double> upper;
};

// What a registration of the driver fills in for the keys a config leaves
// out, and the words it speaks in: "dds_robot", any robot, fills in nothing
// of a robot's (its name is required); "teo" is TEO's.
struct Preset {
  std::string plugin;            // the registered name: errors and warnings start with it
  dds::RobotLink::Defaults link;  // name (empty: required), wrench and camera when the table has none
  std::string participant;       // the DDS participant's name when [dds] names none
  std::string summary;           // describe()'s first line

  static Preset generic();  // "dds_robot"
  static Preset teo();      // "teo": name "teo", participant "cgda_teo_driver"
};

struct DdsRobotOptions {
  std::string plugin = "dds_robot";  // the registration (Preset::plugin), for messages
  std::string robot;               // first topic segment; required
  std::vector<BodyPart> parts;     // at least one
  std::string wrench_sensor;       // e.g. "jr3"; empty: no wrench in perception
  std::string camera;              // e.g. "camera"; empty: no image in perception
  double max_velocity = 0.5;       // [rad/s], fastest any joint is commanded to move
  double max_acceleration = 10;    // [rad/s^2], fastest any joint's commanded speed changes
  double command_period_s = 0.02;  // between two setpoints of the path
  double tolerance = 0.01;         // [rad], |state - target| for "there"
  double settle_timeout_s = 5;     // after the path ends, to get there
  double stale_after_s = 0.5;      // a stream whose latest sample is older has gone quiet
  double startup_timeout_s = 5;    // for the first states and the command readers
  dds::ParticipantOptions dds;

  // The [robot] table: name, wrench, camera and [[parts]] {name, joints}
  // as every DDS tool reads them (cgda::dds::RobotLink), and the driver's
  // own max_velocity, max_acceleration, command_period_s, tolerance, settle_timeout_s,
  // stale_after_s, startup_timeout_s, limits_csv, [dds], [[parts]]
  // {lower, upper}. Limits come
  // from the part (lower/upper [rad]) or else from limits_csv (columns
  // "Joint", "Soft Min", "Soft Max" [rad], e.g. TEO's joint_limits.csv),
  // or else from `model`, the robot's URDF. With `model`, every joint must
  // be one of the URDF's and every limit within the URDF's (1e-6 rad for
  // rounding): a limit beyond what the model allows is an error.
  // `preset` gives the defaults of name, wrench and camera, and the
  // participant's name; without a default, a missing name is an error
  // naming the key.
  static DdsRobotOptions from_config(const Config& config, const Preset& preset = Preset::generic());
  // The driver's numeric keys, declared once (cgda/options.h): read by
  // from_config(), listed by describe(), checked by check().
  void visit(Keys& keys);
  // Throws cgda::Error for the first option out of range: no robot name
  // (or one that is no topic segment), no part, a part
  // without joints or with mismatched limits, a joint in two parts, a
  // speed, period, tolerance or timeout outside what visit() declares.
  void check() const;
};

class DdsRobot : public Robot {
 public:
  explicit DdsRobot(const Config& config);  // Preset::generic()
  // Its config keys, with the defaults `preset` fills in.
  static PluginDescription describe(const Preset& preset = Preset::generic());
  explicit DdsRobot(DdsRobotOptions options);
  ~DdsRobot() override;
  DdsRobot(const DdsRobot&) = delete;
  DdsRobot& operator=(const DdsRobot&) = delete;

  // Every part's joints, parts in config order.
  const std::vector<std::string>& joint_names() const override;
  void execute(std::span<const double> target, std::uint32_t move) override;
  // Commands the measured position (a motion in progress stops there) and
  // sends no more: a pending execute() throws within one command period
  // (streaming) or a quarter of stale_after_s (settling); later ones throw.
  void hold() noexcept override;
  SensorData perceive() override;
  // The streams the config names: a wrench with `wrench`, an image with `camera`.
  SensorRequest provides() const override {
    return {!options().wrench_sensor.empty(), !options().camera.empty(), false};
  }

  const DdsRobotOptions& options() const;

 private:
  void connect();  // waits for the robot side once, at first use
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::dds_robot
