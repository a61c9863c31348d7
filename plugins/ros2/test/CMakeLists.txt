# The ros2 plugin's tests: a fake ros2_control robot (Fast DDS and the ROS 2
# messages only) in the test's process, and as a program of its own for the
# end-to-end OET run with cgda-host.
add_library(cgda_fake_ros2_control STATIC fake_ros2_control.cc)
target_include_directories(cgda_fake_ros2_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_fake_ros2_control PUBLIC cgda_dds PRIVATE cgda_warnings)

add_executable(fake_ros2_control fake_ros2_control_main.cc)
target_link_libraries(fake_ros2_control PRIVATE cgda_fake_ros2_control cgda_warnings CLI11::CLI11)
# A test helper, not a tool: out of bin/.
set_target_properties(fake_ros2_control PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/ros2/bin)

cgda_add_test(ros2_robot_test SOURCES ros2_robot_test.cc LIBS cgda_ros2_core cgda_fake_ros2_control)
add_dependencies(ros2_robot_test cgda_plugin_ros2)

# The end-to-end run: fake_ros2_control and cgda-host with configs/reach-ros2.toml.
cgda_add_test(ros2_run_test SOURCES ros2_run_test.cc LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(ros2_run_test PRIVATE
  CGDA_HOST="$<TARGET_FILE:cgda-host>"
  CGDA_FAKE_ROS2_CONTROL="$<TARGET_FILE:fake_ros2_control>")
add_dependencies(ros2_run_test fake_ros2_control cgda-host cgda_plugin_ros2 cgda_plugin_simbody
  cgda_plugin_simulated cgda_plugin_ee_position cgda_plugin_sst cgda_plugin_oet)
