// Registers the driver over cgda's DDS topics as robot plugin "teo".
#include "cgda/plugin.h"
#include "dds_robot.h"

CGDA_PLUGIN(Robot, cgda::dds_robot::DdsRobot, "teo", "0.1.0")
