# Simulator plugin "simbody": TEO's mental model (URDF -> Simbody), a world
# of objects whose types are object plugins (plugins/objects), the virtual
# camera and the wrist force/torque sensor.
find_package(Simbody REQUIRED)

# The 3-vector reader every world and object table uses (header only).
add_library(cgda_config_vectors INTERFACE)
target_include_directories(cgda_config_vectors INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The robot's part of a world file ([robot] root offset, [tool] frame):
# what the feature plugins read of a world, without its objects.
add_library(cgda_world_robot STATIC world_robot.cc)
target_include_directories(cgda_world_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cgda_world_robot PUBLIC cgda cgda_config_vectors Eigen3::Eigen PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_world_robot PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(cgda_simbody_core STATIC virtual_camera.cc world.cc simbody_simulator.cc simbody_press.cc simbody_scene.cc
  link_collisions.cc simbody_collisions.cc)
# Simbody 3.7 headers are not C++20-clean: its system lives in a C++17 library.
add_library(cgda_multibody STATIC multibody.cc)
set_target_properties(cgda_multibody PROPERTIES CXX_STANDARD 17 CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Debian's Simbody is built without NDEBUG, and some of its inline classes
# change layout with it: compile against its headers the same way.
target_compile_options(cgda_multibody PRIVATE -UNDEBUG)
# Simbody's Mat hands out a row as a reference into its column-major storage
# (Mat.h row()), which UBSan's object-size check reports on every use under
# scripts/fuzz.sh and scripts/sanitize.sh: Simbody's own pattern, so that one
# check is off here, the one file that includes Simbody (a no-op otherwise).
target_compile_options(cgda_multibody PRIVATE -fno-sanitize=object-size)
target_link_libraries(cgda_multibody PUBLIC Eigen3::Eigen PRIVATE cgda_warnings SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(cgda_simbody_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_simbody_core
  PUBLIC cgda cgda_world_robot Eigen3::Eigen
  PRIVATE cgda_warnings fmt::fmt cgda_multibody)
set_target_properties(cgda_simbody_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(simbody simulator plugin.cc)
target_link_libraries(cgda_plugin_simbody PRIVATE cgda_simbody_core)
# The shipped worlds are made of the reference object types.
add_dependencies(cgda_plugin_simbody
  cgda_plugin_paintable_surface cgda_plugin_compliant_surface cgda_plugin_rigid_box cgda_plugin_contact_sphere)

# cgda-probe (docs/cli.md): the mind at one pose, force against depth. It
# reads this plugin's own API (the tool pose, [reach], press()), so it is
# built here, with the simulator's code linked in, next to the plugin it
# probes; the run's other plugins it loads as the host does.
add_executable(cgda-probe probe/cgda-probe.cc)
target_link_libraries(cgda-probe PRIVATE cgda cgda_cli cgda_simbody_core cgda_warnings CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json)
add_dependencies(cgda-probe cgda_plugin_simbody)
install(TARGETS cgda-probe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CGDA_BUILD_TESTS)
  # The contact of every object type: monotonic with depth, one sign, the
  # same through the arm as pressed, and README's force tables.
  cgda_add_test(contact_test SOURCES test/contact_test.cc LIBS cgda_simbody_core)
  add_dependencies(contact_test cgda_plugin_simbody)
  # The probe tool itself: its output and exit codes.
  cgda_add_test(collision_test SOURCES test/collision_test.cc LIBS cgda_simbody_core fmt::fmt)
  target_include_directories(collision_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/framework)  # test_files.h
  add_dependencies(collision_test cgda_plugin_simbody)
  cgda_add_test(probe_test SOURCES test/probe_test.cc LIBS cgda_simbody_core fmt::fmt nlohmann_json::nlohmann_json)
  target_include_directories(probe_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/framework)  # test_files.h
  add_dependencies(probe_test cgda-probe cgda_plugin_simbody cgda_plugin_ee_position cgda_plugin_wrench_axis
                   cgda_plugin_simulated cgda_plugin_sst cgda_plugin_oet)
  cgda_add_test(simbody_test SOURCES test/simbody_test.cc LIBS cgda_simbody_core ${urdfdom_LIBRARIES})
  target_include_directories(simbody_test SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  target_compile_definitions(simbody_test PRIVATE CGDA_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/lib/cgda/test-plugins")
  add_dependencies(simbody_test cgda_plugin_simbody)
endif()

cgda_add_benchmark(simbody_bench SOURCES bench/simbody_bench.cc LIBS cgda_simbody_core DEPENDS cgda_plugin_simbody)
