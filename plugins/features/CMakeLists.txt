# Feature plugins: painted_area (OpenCV, camera image -> painted %),
# ee_position (URDF forward kinematics), wrench_axis (one wrench component).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(cgda_features_core STATIC painted_area.cc ee_position.cc wrench_axis.cc)
target_include_directories(cgda_features_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(cgda_features_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The URDF chain is the SDK's (cgda/kinematics.h); of a world file only the
# robot's part ([robot], [tool]) is read, never its objects.
target_link_libraries(cgda_features_core PUBLIC cgda cgda_world_robot PRIVATE cgda_warnings fmt::fmt ${OpenCV_LIBS})
set_target_properties(cgda_features_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

foreach(_feature painted_area ee_position wrench_axis)
  cgda_add_plugin(${_feature} feature ${_feature}_plugin.cc)
  target_link_libraries(cgda_plugin_${_feature} PRIVATE cgda_features_core)
endforeach()

if(CGDA_BUILD_TESTS)
  cgda_add_test(features_test SOURCES test/features_test.cc LIBS cgda_features_core cgda_simbody_core)
  add_dependencies(features_test cgda_plugin_painted_area cgda_plugin_ee_position cgda_plugin_wrench_axis
    cgda_plugin_simbody)  # its worlds are made of object plugins
endif()

# Its world is made of object plugins.
cgda_add_benchmark(features_bench SOURCES bench/features_bench.cc LIBS cgda_features_core cgda_simbody_core
                   DEPENDS cgda_plugin_simbody)
