// Registers feature plugin "ee_position".
#include "ee_position.h"

#include "cgda/plugin.h"

CGDA_PLUGIN(Feature, cgda::features::EndEffectorPosition, "ee_position", "0.1.0")
