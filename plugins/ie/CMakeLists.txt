# Strategy plugin "ie": Individual Evolution (paper Alg. 2).
cgda_reference_plugin(ie strategy SOURCES individual_evolution.cc TEST_LIBS cgda_sst_core cgda_toy)
