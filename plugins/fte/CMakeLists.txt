# Strategy plugin "fte": Full Trajectory Evolution (paper Alg. 1).
add_library(cgda_fte_core STATIC full_trajectory_evolution.cc)
target_include_directories(cgda_fte_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_fte_core PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_fte_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(fte strategy plugin.cc)
target_link_libraries(cgda_plugin_fte PRIVATE cgda_fte_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(fte_test SOURCES test/fte_test.cc LIBS cgda_fte_core cgda_sst_core cgda_toy)
  add_dependencies(fte_test cgda_plugin_fte)
endif()
