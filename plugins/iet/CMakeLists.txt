# Strategy plugin "iet": Incrementally Evolved Trajectories (paper Alg. 3).
add_library(cgda_iet_core STATIC incrementally_evolved_trajectories.cc)
target_include_directories(cgda_iet_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_iet_core PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_iet_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(iet strategy plugin.cc)
target_link_libraries(cgda_plugin_iet PRIVATE cgda_iet_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(iet_test SOURCES test/iet_test.cc LIBS cgda_iet_core cgda_sst_core cgda_toy)
  add_dependencies(iet_test cgda_plugin_iet)
endif()
