# Strategy plugin "fte": Full Trajectory Evolution (paper Alg. 1).
cgda_reference_plugin(fte strategy SOURCES full_trajectory_evolution.cc TEST_LIBS cgda_sst_core cgda_toy)
