# Optimizer plugin "de": differential evolution, DE/rand/1/bin.
add_library(cgda_de_core STATIC differential_evolution.cc)
target_include_directories(cgda_de_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_de_core PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_de_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(de optimizer plugin.cc)
target_link_libraries(cgda_plugin_de PRIVATE cgda_de_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(de_test SOURCES test/de_test.cc LIBS cgda_de_core)
endif()
if(CGDA_BUILD_TESTS)
  add_dependencies(de_test cgda_plugin_de)
endif()
