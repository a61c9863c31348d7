# The robot driver over cgda's DDS topics (docs/topics.md), registered as
# robot plugin "teo" (TEO's settings).
add_library(cgda_dds_robot_core STATIC dds_robot.cc dds_robot_options.cc dds_robot_samples.cc velocity_limited_path.cc)
target_include_directories(cgda_dds_robot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_dds_robot_core PUBLIC cgda cgda_dds PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_dds_robot_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(teo robot teo_plugin.cc)
target_link_libraries(cgda_plugin_teo PRIVATE cgda_dds_robot_core)
# Fast DDS keeps process-wide threads and singletons (logging, shared-memory
# watchdog) after the last participant is deleted: never unload it with the
# plugin. nodelete on the plugin keeps it and its libraries mapped.
target_link_options(cgda_plugin_teo PRIVATE -Wl,-z,nodelete)

if(CGDA_BUILD_TESTS)
  cgda_add_test(dds_robot_test SOURCES test/dds_robot_test.cc test/dds_robot_one_writer_test.cc
    test/velocity_limited_path_test.cc LIBS cgda_dds_robot_core)
  add_dependencies(dds_robot_test cgda_plugin_teo)
endif()
