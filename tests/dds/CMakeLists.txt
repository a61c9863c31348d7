# DDS transport suites: tests/dds/*_test.cc, one executable each, all on
# loopback with the framework's localhost-only participant, each test on a
# domain id of its own (see domain_ids.h).
file(GLOB _dds_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
# A peer process for the multi-process and network-namespace tests.
add_executable(cgda_dds_peer ${CMAKE_CURRENT_SOURCE_DIR}/dds_peer.cc)
target_link_libraries(cgda_dds_peer PRIVATE cgda_dds cgda_warnings CLI11::CLI11)
# A test helper, not a tool: out of bin/ (which holds the tools a user runs).
set_target_properties(cgda_dds_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/dds/bin)
foreach(_src IN LISTS _dds_tests)
  get_filename_component(_name ${_src} NAME_WE)
  cgda_add_test(${_name} SOURCES ${_src} LIBS cgda_dds)
  target_compile_definitions(${_name} PRIVATE
    CGDA_DDS_PEER="$<TARGET_FILE:cgda_dds_peer>"
    CGDA_ECHO="$<TARGET_FILE:cgda-echo>")
  add_dependencies(${_name} cgda_dds_peer cgda-echo)
endforeach()

# The end-to-end DDS run (world_test.cc): cgda-world, cgda-host with the teo
# driver, cgda-echo, cgda-record and cgda-generalize, with the real configs
# and the plugins they load.
if(TARGET world_test)
  target_compile_definitions(world_test PRIVATE
    CGDA_WORLD="$<TARGET_FILE:cgda-world>"
    CGDA_HOST="$<TARGET_FILE:cgda-host>"
    CGDA_RECORD="$<TARGET_FILE:cgda-record>"
    CGDA_GENERALIZE="$<TARGET_FILE:cgda-generalize>")
  add_dependencies(world_test cgda-world cgda-host cgda-record cgda-generalize
    cgda_plugin_simbody cgda_plugin_teo cgda_plugin_simulated cgda_plugin_painted_area
    cgda_plugin_ee_position cgda_plugin_wrench_axis cgda_plugin_sst cgda_plugin_oet)
endif()

# DDS Security on the robot link (security_test.cc): the secured cgda-world
# and cgda-host with the certificates scripts/make-dds-security.sh makes (openssl).
if(TARGET security_test)
  target_compile_definitions(security_test PRIVATE
    CGDA_WORLD="$<TARGET_FILE:cgda-world>"
    CGDA_HOST="$<TARGET_FILE:cgda-host>"
    CGDA_ESTOP="$<TARGET_FILE:cgda-estop>")
  add_dependencies(security_test cgda-world cgda-host cgda-estop
    cgda_plugin_simbody cgda_plugin_teo cgda_plugin_painted_area cgda_plugin_sst cgda_plugin_oet)
endif()

# cgda-jog against cgda-world (jog_test.cc), under tmux and from a script.
if(TARGET jog_test)
  add_dependencies(jog_test cgda-jog cgda-world cgda-echo cgda_plugin_simbody cgda_plugin_paintable_surface)
  target_link_libraries(jog_test PRIVATE fmt::fmt)
endif()

# Orderly stops over DDS (stop_test.cc): cgda-host against cgda-world,
# stopped by SIGINT or by the world's death; cgda-echo reads the summary.
if(TARGET stop_test)
  target_compile_definitions(stop_test PRIVATE
    CGDA_WORLD="$<TARGET_FILE:cgda-world>"
    CGDA_HOST="$<TARGET_FILE:cgda-host>")
  add_dependencies(stop_test cgda-world cgda-host
    cgda_plugin_simbody cgda_plugin_teo cgda_plugin_painted_area cgda_plugin_sst cgda_plugin_oet)
endif()

# The robot side that holds (hold_test.cc): the peer as a controller to
# kill, cgda-host with the teo driver over the world in the test's process.
if(TARGET hold_test)
  target_compile_definitions(hold_test PRIVATE CGDA_HOST="$<TARGET_FILE:cgda-host>"
    CGDA_ESTOP="$<TARGET_FILE:cgda-estop>")
  add_dependencies(hold_test cgda-host cgda-estop cgda_plugin_simbody cgda_plugin_teo cgda_plugin_painted_area
    cgda_plugin_sst cgda_plugin_oet)
endif()

# cgda-world playing a ROS 2 robot (ros2_world_test.cc), with the ros2 robot
# plugin on the host side.
if(TARGET ros2_world_test)
  target_compile_definitions(ros2_world_test PRIVATE
    CGDA_WORLD="$<TARGET_FILE:cgda-world>"
    CGDA_HOST="$<TARGET_FILE:cgda-host>"
    CGDA_RECORD="$<TARGET_FILE:cgda-record>"
    CGDA_GENERALIZE="$<TARGET_FILE:cgda-generalize>")
  add_dependencies(ros2_world_test cgda-world cgda-host cgda-record cgda-generalize
    cgda_plugin_simbody cgda_plugin_ros2 cgda_plugin_painted_area
    cgda_plugin_ee_position cgda_plugin_wrench_axis cgda_plugin_sst cgda_plugin_oet)
endif()

# Standard IDL: Cyclone DDS's idlc (scripts/install-deps.sh installs it).
find_program(CGDA_IDLC idlc)
if(CGDA_IDLC)
  add_test(NAME idl.compiles_with_another_vendors_idlc
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/idl_other_vendor.sh ${PROJECT_SOURCE_DIR}/idl)
else()
  message(WARNING "idlc (cyclonedds-tools) not found: the IDL portability test is not registered")
endif()

# The robot side's count of motor executions (world_commands_test.cc):
# world_commands.h is private to cgda_dds.
if(TARGET world_commands_test)
  target_include_directories(world_commands_test PRIVATE ${PROJECT_SOURCE_DIR}/framework/dds/src)
endif()
