// Registers the TEO driver as robot plugin "teo".
#include "cgda/plugin.h"
#include "teo_driver.h"

CGDA_PLUGIN(Robot, cgda::teo::TeoDriver, "teo", "0.1.0")
