// Registers feature plugin "painted_area".
#include "painted_area.h"

#include "cgda/plugin.h"

CGDA_PLUGIN(Feature, cgda::features::PaintedArea, "painted_area", "0.1.0")
