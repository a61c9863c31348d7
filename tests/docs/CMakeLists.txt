# The references in docs/ tested against the code: docs/config.md against the
# keys cgda-host and the reference plugins ask for, docs/cli.md against every
# tool's --help.
cgda_add_test(docs_test SOURCES docs_test.cc)
target_include_directories(docs_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/framework)  # test_files.h
target_compile_definitions(docs_test PRIVATE CGDA_BENCHMARKS_BUILT=$<BOOL:${CGDA_BUILD_BENCHMARKS}>)
# It runs the tools and loads every reference plugin: build them first.
file(GLOB _tool_sources ${PROJECT_SOURCE_DIR}/framework/apps/*.cc ${PROJECT_SOURCE_DIR}/framework/dds/apps/*.cc
     ${PROJECT_SOURCE_DIR}/framework/dds/bench/*.cc ${PROJECT_SOURCE_DIR}/plugins/simbody/probe/*.cc)
foreach(_src IN LISTS _tool_sources)
  get_filename_component(_tool ${_src} NAME_WE)
  if(TARGET ${_tool})
    add_dependencies(docs_test ${_tool})
  endif()
endforeach()
foreach(_plugin simbody painted_area ee_position wrench_axis sst de fte ie iet oet simulated dds_robot teo)
  if(TARGET cgda_plugin_${_plugin})
    add_dependencies(docs_test cgda_plugin_${_plugin})
  endif()
endforeach()
