# The reference plugins' own helper (not installed; third-party plugins use
# cgda_add_plugin of CgdaPlugin.cmake): a plugin whose algorithm is a static
# library cgda_NAME_core, so that its tests reach the algorithm directly,
# and whose module adds only the registration, plugin.cc; its test is
# test/NAME_test.cc. plugins/fte, ie, iet, oet, sst and de are made so.
#   cgda_reference_plugin(NAME KIND SOURCES a.cc ... [TEST_LIBS lib ...])
function(cgda_reference_plugin name kind)
  cmake_parse_arguments(P "" "" "SOURCES;TEST_LIBS" ${ARGN})
  set(_core cgda_${name}_core)
  add_library(${_core} STATIC ${P_SOURCES})
  target_include_directories(${_core} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_core} PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
  set_target_properties(${_core} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  cgda_add_plugin(${name} ${kind} plugin.cc)
  target_link_libraries(cgda_plugin_${name} PRIVATE ${_core})
  if(CGDA_BUILD_TESTS)
    cgda_add_test(${name}_test SOURCES test/${name}_test.cc LIBS ${_core} ${P_TEST_LIBS})
    add_dependencies(${name}_test cgda_plugin_${name})
  endif()
endfunction()
