# Strategy plugin "fte": Full Trajectory Evolution (paper Alg. 1).
cgda_reference_plugin(fte strategy SOURCES full_trajectory_evolution.cc TEST_LIBS cgda_sst_core cgda_toy)

# What configs/iron.toml loads.
cgda_add_benchmark(fte_bench SOURCES bench/fte_bench.cc
                   DEPENDS cgda_plugin_simbody cgda_plugin_fte cgda_plugin_de cgda_plugin_simulated
                           cgda_plugin_ee_position cgda_plugin_wrench_axis cgda_plugin_compliant_surface
                           cgda_plugin_contact_sphere)
