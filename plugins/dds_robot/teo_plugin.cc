// Registers the dds_robot driver with TEO's settings (Preset::teo()) as
// robot plugin "teo": the robot's name is "teo" unless the config says
// otherwise, so that a config written for TEO means what it always meant.
#include "cgda/plugin.h"
#include "dds_robot.h"

namespace {

class TeoRobot : public cgda::dds_robot::DdsRobot {
 public:
  explicit TeoRobot(const cgda::Config& config)
      : DdsRobot(cgda::dds_robot::DdsRobotOptions::from_config(config, cgda::dds_robot::Preset::teo())) {}
  static cgda::PluginDescription describe() { return DdsRobot::describe(cgda::dds_robot::Preset::teo()); }
};

}  // namespace

CGDA_PLUGIN(Robot, TeoRobot, "teo", "0.1.0")
