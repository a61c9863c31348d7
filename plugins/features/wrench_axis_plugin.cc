// Registers feature plugin "wrench_axis".
#include "wrench_axis.h"

#include "cgda/plugin.h"

CGDA_PLUGIN(Feature, cgda::features::WrenchAxis, "wrench_axis", "0.1.0")
