# cgda_add_test(NAME SOURCES... [LIBS libs...])
# A GoogleTest executable registered with ctest (one ctest entry per test
# case). Tests know where the sources, the build tree and ../shared are.
function(cgda_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE cgda cgda_warnings GTest::gtest GTest::gmock GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CGDA_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CGDA_SHARED_DIR="${CGDA_SHARED_DIR}"
    CGDA_PLUGIN_DIR="${CGDA_BUILD_PLUGIN_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "CGDA_PLUGIN_PATH=")
endfunction()

# cgda_add_benchmark(NAME SOURCES... [LIBS libs...] [DEPENDS targets...])
# A Google Benchmark executable in build/bench/ (benchmarks are for
# developers, not tools: never installed), when CGDA_BUILD_BENCHMARKS is on.
# It knows where the sources are; DEPENDS are the plugins its configs load.
function(cgda_add_benchmark name)
  if(NOT CGDA_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "" "SOURCES;LIBS;DEPENDS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE cgda cgda_warnings benchmark::benchmark ${B_LIBS})
  target_compile_definitions(${name} PRIVATE CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CGDA_PLUGIN_DIR="${CGDA_BUILD_PLUGIN_DIR}")
  if(B_DEPENDS)
    add_dependencies(${name} ${B_DEPENDS})
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()
