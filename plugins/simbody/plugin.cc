// Registers the Simbody simulator as plugin "simbody" (kind simulator).
#include "cgda/plugin.h"
#include "cgda/simulator.h"
#include "simbody_simulator.h"

CGDA_PLUGIN(Simulator, cgda::sim::SimbodySimulator, "simbody", "0.1.0")
