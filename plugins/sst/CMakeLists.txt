# Optimizer plugin "sst": the Steady State Tournament (docs/algorithms.md §5).
# The algorithm is a static library so that its tests reach the operators
# directly; the plugin module adds only the registration.
add_library(cgda_sst_core STATIC crossover.cc steady_state_tournament.cc)
target_include_directories(cgda_sst_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_sst_core PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_sst_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(sst optimizer plugin.cc)
target_link_libraries(cgda_plugin_sst PRIVATE cgda_sst_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(sst_test SOURCES test/sst_test.cc LIBS cgda_sst_core)
endif()
if(CGDA_BUILD_TESTS)
  add_dependencies(sst_test cgda_plugin_sst)
endif()
