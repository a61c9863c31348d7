# A third-party feature plugin, built against an installed cgda only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/cgda/prefix && cmake --build build
#   CGDA_PLUGIN_PATH=build PREFIX/bin/cgda-host --config ee-distance.toml
# Copy this folder, rename the plugin, keep the shape.
cmake_minimum_required(VERSION 3.25)
project(cgda_ee_distance LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cgda REQUIRED)

# One call: hidden visibility, -Wl,--no-undefined, linked to cgda::cgda (which
# holds the kinematics of cgda/kinematics.h: no URDF parser of its own).
cgda_add_plugin(ee_distance feature ee_distance.cc)

# The plugin's test loads it through the real loader, as cgda-host does, and
# checks it against the installed ee_position plugin.
find_package(GTest)
if(GTest_FOUND)
  enable_testing()
  add_executable(ee_distance_test test/ee_distance_test.cc)
  target_link_libraries(ee_distance_test PRIVATE cgda::cgda GTest::gtest_main)
  # The TEO model the installed package ships (share/cgda/configs).
  get_filename_component(_prefix "${cgda_DIR}/../../.." ABSOLUTE)
  set(TEO_URDF "${_prefix}/share/cgda/configs/teo/teo.urdf" CACHE FILEPATH "a URDF for the test")
  target_compile_definitions(ee_distance_test PRIVATE
    PLUGIN_DIR="$<TARGET_FILE_DIR:cgda_plugin_ee_distance>" TEO_URDF="${TEO_URDF}"
    REFERENCE_PLUGIN_DIR="${_prefix}/${CGDA_INSTALL_PLUGIN_DIR}")
  add_test(NAME ee_distance_test COMMAND ee_distance_test)
endif()
