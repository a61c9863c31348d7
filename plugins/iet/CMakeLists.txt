# Strategy plugin "iet": Incrementally Evolved Trajectories (paper Alg. 3).
cgda_reference_plugin(iet strategy SOURCES incrementally_evolved_trajectories.cc TEST_LIBS cgda_sst_core cgda_toy)
