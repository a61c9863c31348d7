// Registers the ros2_control driver as robot plugin "ros2".
#include "cgda/plugin.h"
#include "ros2_robot.h"

CGDA_PLUGIN(Robot, cgda::ros2::Ros2Robot, "ros2", "0.1.0")
