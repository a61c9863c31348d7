# Strategy plugin "oet": Online Evolved Trajectories (paper Alg. 7).
cgda_reference_plugin(oet strategy SOURCES online_evolved_trajectories.cc TEST_LIBS cgda_sst_core cgda_toy)

cgda_add_benchmark(oet_bench SOURCES bench/oet_bench.cc DEPENDS cgda_plugin_simbody)
# What configs/paint.toml and iron.toml load.
cgda_add_benchmark(oet_step_bench SOURCES bench/oet_step_bench.cc
                   DEPENDS cgda_plugin_oet cgda_plugin_sst cgda_plugin_simbody cgda_plugin_simulated
                           cgda_plugin_painted_area cgda_plugin_paintable_surface cgda_plugin_ee_position
                           cgda_plugin_wrench_axis cgda_plugin_compliant_surface cgda_plugin_contact_sphere)
