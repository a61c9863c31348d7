// Registers Individual Evolution as strategy plugin "ie".
#include "cgda/plugin.h"
#include "individual_evolution.h"

CGDA_PLUGIN(Strategy, cgda::ie::IndividualEvolution, "ie", "0.1.0")
