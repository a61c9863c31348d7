# Optimizer plugin "sst": the Steady State Tournament (docs/algorithms.md §5),
# its operators reached directly by its tests through cgda_sst_core.
cgda_reference_plugin(sst optimizer SOURCES crossover.cc steady_state_tournament.cc)
