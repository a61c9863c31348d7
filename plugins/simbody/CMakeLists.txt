# Simulator plugin "simbody": TEO's mental model (URDF -> Simbody), the paint
# and iron worlds, the virtual camera. The core is a static library shared
# with the feature plugins (URDF chain, wall, camera) and the tests.
find_package(Simbody REQUIRED)

add_library(cgda_simbody_core STATIC
  wall.cc virtual_camera.cc world.cc simbody_simulator.cc)
# Simbody 3.7 headers are not C++20-clean: its system lives in a C++17 library.
add_library(cgda_multibody STATIC multibody.cc)
set_target_properties(cgda_multibody PROPERTIES CXX_STANDARD 17 CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Debian's Simbody is built without NDEBUG, and some of its inline classes
# change layout with it: compile against its headers the same way.
target_compile_options(cgda_multibody PRIVATE -UNDEBUG)
target_link_libraries(cgda_multibody PUBLIC Eigen3::Eigen PRIVATE cgda_warnings SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(cgda_simbody_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_simbody_core
  PUBLIC cgda Eigen3::Eigen
  PRIVATE cgda_warnings fmt::fmt cgda_multibody)
set_target_properties(cgda_simbody_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(simbody simulator plugin.cc)
target_link_libraries(cgda_plugin_simbody PRIVATE cgda_simbody_core)

if(CGDA_BUILD_TESTS)
  cgda_add_test(simbody_test SOURCES test/simbody_test.cc LIBS cgda_simbody_core ${urdfdom_LIBRARIES})
  target_include_directories(simbody_test SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  add_dependencies(simbody_test cgda_plugin_simbody)
endif()

if(CGDA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(simbody_bench bench/simbody_bench.cc)
  target_link_libraries(simbody_bench PRIVATE cgda_simbody_core cgda_warnings benchmark::benchmark)
  target_compile_definitions(simbody_bench PRIVATE CGDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
