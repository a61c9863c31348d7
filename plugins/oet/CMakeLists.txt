# Strategy plugin "oet": Online Evolved Trajectories (paper Alg. 7).
cgda_reference_plugin(oet strategy SOURCES online_evolved_trajectories.cc TEST_LIBS cgda_sst_core cgda_toy)

if(CGDA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(oet_bench bench/oet_bench.cc)
  target_link_libraries(oet_bench PRIVATE cgda cgda_warnings benchmark::benchmark)
  target_compile_definitions(oet_bench PRIVATE CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               CGDA_PLUGIN_DIR="${CGDA_BUILD_PLUGIN_DIR}")
  add_dependencies(oet_bench cgda_plugin_simbody)
  add_executable(oet_step_bench bench/oet_step_bench.cc)
  target_link_libraries(oet_step_bench PRIVATE cgda cgda_warnings benchmark::benchmark)
  target_compile_definitions(oet_step_bench PRIVATE CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # What configs/paint.toml and iron.toml load.
  add_dependencies(oet_step_bench cgda_plugin_oet cgda_plugin_sst cgda_plugin_simbody cgda_plugin_simulated
                   cgda_plugin_painted_area cgda_plugin_paintable_surface cgda_plugin_ee_position
                   cgda_plugin_wrench_axis cgda_plugin_compliant_surface cgda_plugin_contact_sphere)
  # Benchmarks are for developers, not tools: build/bench/, not bin/.
  set_target_properties(oet_bench oet_step_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
