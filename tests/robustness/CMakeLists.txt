# The catalogue of bad inputs (issue 11, item 7): every tool run on bad
# configs, --set values, models, demonstrations, worlds, URDFs and command
# lines; one ctest entry per case.
cgda_add_test(robustness_test
  SOURCES robustness_test.cc catalogue_support.cc catalogue_config.cc catalogue_files.cc catalogue_cli.cc
  LIBS fmt::fmt)
target_include_directories(robustness_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/framework)
# The tools it runs and the plugins they load.
foreach(_t cgda-host cgda-generalize cgda-recognize cgda-world cgda-record cgda-echo cgda-experiment cgda-probe
        cgda_test_plugins cgda_plugin_simbody cgda_plugin_simulated cgda_plugin_teo cgda_plugin_sst cgda_plugin_oet
        cgda_plugin_painted_area cgda_plugin_paintable_surface cgda_plugin_ee_position cgda_plugin_wrench_axis)
  if(TARGET ${_t})
    add_dependencies(robustness_test ${_t})
  endif()
endforeach()
