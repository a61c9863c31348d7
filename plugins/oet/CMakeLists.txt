# Strategy plugin "oet": Online Evolved Trajectories (paper Alg. 7).
add_library(cgda_oet_core STATIC online_evolved_trajectories.cc)
target_include_directories(cgda_oet_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_oet_core PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_oet_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(oet strategy plugin.cc)
target_link_libraries(cgda_plugin_oet PRIVATE cgda_oet_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(oet_test SOURCES test/oet_test.cc LIBS cgda_oet_core cgda_sst_core cgda_toy)
  add_dependencies(oet_test cgda_plugin_oet)
endif()

if(CGDA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(oet_bench bench/oet_bench.cc)
  target_link_libraries(oet_bench PRIVATE cgda cgda_warnings benchmark::benchmark)
  target_compile_definitions(oet_bench PRIVATE CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               CGDA_PLUGIN_DIR="${CGDA_BUILD_PLUGIN_DIR}")
  add_dependencies(oet_bench cgda_plugin_simbody)
  # Benchmarks are for developers, not tools: build/bench/, not bin/.
  set_target_properties(oet_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
