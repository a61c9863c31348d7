# Strategy plugin "gmr": the paper's purely geometric baseline, Gaussian
# Mixture Models and Regression of the demonstrated end-effector path
# (OpenCV's EM), followed by inverse kinematics on the URDF.
find_package(OpenCV 4 REQUIRED COMPONENTS core ml)

add_library(cgda_gmr_core STATIC gmr.cc inverse_kinematics.cc geometric_imitation.cc)
target_include_directories(cgda_gmr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(cgda_gmr_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Of a world file only the robot's part ([robot], [tool]) is read, as ee_position does.
target_link_libraries(cgda_gmr_core PUBLIC cgda cgda_world_robot PRIVATE cgda_warnings cgda_plot fmt::fmt
  opencv_core opencv_ml)
set_target_properties(cgda_gmr_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(gmr strategy plugin.cc)
target_link_libraries(cgda_plugin_gmr PRIVATE cgda_gmr_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(gmr_test SOURCES test/gmr_test.cc LIBS cgda_gmr_core)
  # The end-to-end case runs configs/paint-gmr.toml: every plugin it names.
  add_dependencies(gmr_test cgda_plugin_gmr cgda_plugin_simbody cgda_plugin_painted_area cgda_plugin_sst
    cgda_plugin_simulated cgda_plugin_paintable_surface)
endif()
