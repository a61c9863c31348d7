# Strategy plugin "fte": Full Trajectory Evolution (paper Alg. 1).
cgda_reference_plugin(fte strategy SOURCES full_trajectory_evolution.cc TEST_LIBS cgda_sst_core cgda_toy)

if(CGDA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(fte_bench bench/fte_bench.cc)
  target_link_libraries(fte_bench PRIVATE cgda cgda_warnings benchmark::benchmark)
  target_compile_definitions(fte_bench PRIVATE CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # What configs/iron.toml loads.
  add_dependencies(fte_bench cgda_plugin_simbody cgda_plugin_fte cgda_plugin_de cgda_plugin_simulated
                   cgda_plugin_ee_position cgda_plugin_wrench_axis cgda_plugin_compliant_surface
                   cgda_plugin_contact_sphere)
  # Benchmarks are for developers, not tools: build/bench/, not bin/.
  set_target_properties(fte_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
