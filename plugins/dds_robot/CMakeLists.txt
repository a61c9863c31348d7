# The robot driver over cgda's DDS topics (docs/topics.md), one library,
# registered twice: robot plugin "dds_robot" (any robot: no robot's
# defaults) and "teo" (the same driver with TEO's settings). The loader
# takes one plugin from each module, so each name is a small module of its
# own over cgda_dds_robot_core.
add_library(cgda_dds_robot_core STATIC dds_robot.cc dds_robot_options.cc dds_robot_samples.cc velocity_limited_path.cc)
target_include_directories(cgda_dds_robot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_dds_robot_core PUBLIC cgda cgda_dds PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_dds_robot_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

foreach(_plugin dds_robot teo)
  cgda_add_plugin(${_plugin} robot ${_plugin}_plugin.cc)
  target_link_libraries(cgda_plugin_${_plugin} PRIVATE cgda_dds_robot_core)
  # Fast DDS keeps process-wide threads and singletons (logging, shared-memory
  # watchdog) after the last participant is deleted: never unload it with the
  # plugin. nodelete on the plugin keeps it and its libraries mapped.
  target_link_options(cgda_plugin_${_plugin} PRIVATE -Wl,-z,nodelete)
endforeach()

if(CGDA_BUILD_TESTS)
  # Against a fake robot over DDS (domains 150..169, docs/topics.md).
  cgda_add_test(dds_robot_test SOURCES test/dds_robot_test.cc test/dds_robot_one_writer_test.cc
    test/velocity_limited_path_test.cc LIBS cgda_dds_robot_core)
  add_dependencies(dds_robot_test cgda_plugin_teo)
  # The options and declarations alone: no participant, no DDS traffic.
  cgda_add_test(dds_robot_options_test SOURCES test/dds_robot_options_test.cc LIBS cgda_dds_robot_core)
  add_dependencies(dds_robot_options_test cgda_plugin_dds_robot cgda_plugin_teo)
endif()
