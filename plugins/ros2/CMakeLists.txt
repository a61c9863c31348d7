# Robot plugin "ros2": any ros2_control robot over ROS 2's DDS conventions
# (docs/ros2.md), with no ROS 2 installed.
add_library(cgda_ros2_core STATIC ros2_robot.cc ros2_streams.cc)
target_include_directories(cgda_ros2_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_ros2_core PUBLIC cgda cgda_dds PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_ros2_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(ros2 robot plugin.cc)
target_link_libraries(cgda_plugin_ros2 PRIVATE cgda_ros2_core)
# As for teo: Fast DDS keeps process-wide threads after its last participant,
# so the plugin is never unloaded.
target_link_options(cgda_plugin_ros2 PRIVATE -Wl,-z,nodelete)

if(CGDA_BUILD_TESTS)
  add_subdirectory(test)
endif()
