# Strategy plugin "ie": Individual Evolution (paper Alg. 2).
add_library(cgda_ie_core STATIC individual_evolution.cc)
target_include_directories(cgda_ie_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_ie_core PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_ie_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(ie strategy plugin.cc)
target_link_libraries(cgda_plugin_ie PRIVATE cgda_ie_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(ie_test SOURCES test/ie_test.cc LIBS cgda_ie_core cgda_sst_core cgda_toy)
  add_dependencies(ie_test cgda_plugin_ie)
endif()
