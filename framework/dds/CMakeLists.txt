# cgda_dds: the DDS transport helpers (Fast DDS 2.9) over the generated
# cgda::msg types of idl/: a localhost-only Participant, typed
# Publisher/Subscriber, the progress publisher; apps (cgda-echo) and a
# benchmark. A library of its own so that nothing else needs Fast DDS.
find_package(fastrtps REQUIRED)
# OpenSSL (libcrypto) names a DDS Security file Fast DDS refused (security_fault.cc).
find_package(OpenSSL REQUIRED)

file(GLOB CGDA_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(cgda_dds SHARED ${CGDA_DDS_SOURCES})
add_library(cgda::dds ALIAS cgda_dds)
target_include_directories(cgda_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# cgda_idl carries the generated headers (SYSTEM) and Fast DDS / Fast CDR.
target_link_libraries(cgda_dds
  PUBLIC cgda cgda_idl fastrtps nlohmann_json::nlohmann_json
  PRIVATE cgda_warnings fmt::fmt OpenSSL::Crypto)
set_target_properties(cgda_dds PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS cgda_dds LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/cgda DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# apps/NAME.cc -> executable NAME
file(GLOB CGDA_DDS_APPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cc)
foreach(app_src IN LISTS CGDA_DDS_APPS)
  get_filename_component(app ${app_src} NAME_WE)
  add_executable(${app} ${app_src})
  target_link_libraries(${app} PRIVATE cgda_dds cgda_cli cgda_warnings CLI11::CLI11 fmt::fmt)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

if(CGDA_BUILD_BENCHMARKS)
  file(GLOB CGDA_DDS_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  foreach(bench_src IN LISTS CGDA_DDS_BENCHES)
    get_filename_component(bench ${bench_src} NAME_WE)
    add_executable(${bench} ${bench_src})
    target_link_libraries(${bench} PRIVATE cgda_dds cgda_cli cgda_warnings CLI11::CLI11 fmt::fmt)
  endforeach()
endif()

# The transport's tests live in tests/dds (registered from here so that the
# suite list in tests/CMakeLists.txt need not change).
if(CGDA_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/dds/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/dds ${PROJECT_BINARY_DIR}/tests/dds)
endif()
