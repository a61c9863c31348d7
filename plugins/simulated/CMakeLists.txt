# Robot plugin "simulated": a world of its own, made from a simulator plugin.
add_library(cgda_simulated_core STATIC simulated_robot.cc)
target_include_directories(cgda_simulated_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_simulated_core PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_simulated_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(simulated robot plugin.cc)
target_link_libraries(cgda_plugin_simulated PRIVATE cgda_simulated_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(simulated_test SOURCES test/simulated_test.cc LIBS cgda_simulated_core cgda_oet_core cgda_sst_core cgda_toy)
  add_dependencies(simulated_test cgda_plugin_simulated cgda_plugin_toy)
endif()
