// Registers the geometric baseline (GMM/GMR + inverse kinematics) as strategy plugin "gmr".
#include "cgda/plugin.h"
#include "geometric_imitation.h"

CGDA_PLUGIN(Strategy, cgda::gmr::GeometricImitation, "gmr", "0.1.0")
