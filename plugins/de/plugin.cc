// Registers differential evolution (DE/rand/1/bin) as optimizer plugin "de".
#include "cgda/plugin.h"
#include "differential_evolution.h"

CGDA_PLUGIN(Optimizer, cgda::de::DifferentialEvolution, "de", "0.1.0")
