// Registers the driver as robot plugin "dds_robot": any robot over cgda's
// DDS topics, with no robot's defaults (Preset::generic(): `name` is required).
#include "cgda/plugin.h"
#include "dds_robot.h"

CGDA_PLUGIN(Robot, cgda::dds_robot::DdsRobot, "dds_robot", "0.1.0")
