# DDS transport suites: tests/dds/*_test.cc, one executable each, all on
# loopback with the framework's localhost-only participant, each test on a
# domain id of its own (see domain_ids.h).
file(GLOB _dds_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
# A peer process for the multi-process and network-namespace tests.
add_executable(cgda_dds_peer ${CMAKE_CURRENT_SOURCE_DIR}/dds_peer.cc)
target_link_libraries(cgda_dds_peer PRIVATE cgda_dds cgda_warnings CLI11::CLI11)
foreach(_src IN LISTS _dds_tests)
  get_filename_component(_name ${_src} NAME_WE)
  cgda_add_test(${_name} SOURCES ${_src} LIBS cgda_dds)
  target_compile_definitions(${_name} PRIVATE
    CGDA_DDS_PEER="$<TARGET_FILE:cgda_dds_peer>"
    CGDA_ECHO="$<TARGET_FILE:cgda-echo>")
  add_dependencies(${_name} cgda_dds_peer cgda-echo)
endforeach()
