# Optimizer plugin "de": differential evolution, DE/rand/1/bin.
cgda_reference_plugin(de optimizer SOURCES differential_evolution.cc)
