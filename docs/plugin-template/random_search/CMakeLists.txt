# A third-party cgda plugin, built against an installed cgda only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/cgda/prefix && cmake --build build
# Copy this folder, rename the plugin, keep the shape.
cmake_minimum_required(VERSION 3.25)
project(cgda_random_search LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cgda REQUIRED)

# One call: hidden visibility, -Wl,--no-undefined, linked to cgda::cgda.
cgda_add_plugin(random_search optimizer random_search.cc)

# The plugin's test loads it through the real loader, as cgda-host does.
find_package(GTest)
if(GTest_FOUND)
  enable_testing()
  add_executable(random_search_test test/random_search_test.cc)
  target_link_libraries(random_search_test PRIVATE cgda::cgda GTest::gtest_main)
  target_compile_definitions(random_search_test PRIVATE PLUGIN_DIR="$<TARGET_FILE_DIR:cgda_plugin_random_search>")
  add_test(NAME random_search_test COMMAND random_search_test)
endif()
