# End-to-end suites: the real configs through the Host library and the real
# binaries. tests/e2e/*_test.cc, one executable each; they need every plugin.
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(_src IN LISTS _tests)
  get_filename_component(_name ${_src} NAME_WE)
  cgda_add_test(e2e_${_name} SOURCES ${_src} LIBS nlohmann_json::nlohmann_json fmt::fmt)
  target_include_directories(e2e_${_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/framework)  # test_files.h
endforeach()
