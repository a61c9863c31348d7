// Registers the simulated robot as robot plugin "simulated".
#include "cgda/plugin.h"
#include "simulated_robot.h"

CGDA_PLUGIN(Robot, cgda::simulated::SimulatedRobot, "simulated", "0.1.0")
