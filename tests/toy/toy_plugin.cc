// Registers the toy world as simulator plugin "toy" (test-only).
#include "cgda/plugin.h"
#include "toy_simulator.h"

CGDA_PLUGIN(Simulator, cgda::toy::ToySimulator, "toy", "0.1.0")
