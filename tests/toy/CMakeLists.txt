# A toy simulator for strategy and robot tests: a static library the tests
# link directly, and a test-only plugin "toy" kept out of the plugin folder
# the host searches (tests add ${PROJECT_BINARY_DIR}/lib/cgda/test-plugins).
add_library(cgda_toy STATIC toy_simulator.cc toy_world.cc)
target_include_directories(cgda_toy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_toy PUBLIC cgda PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_toy PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# Not installed: a test plugin stays in the build tree.
unset(CGDA_INSTALL_PLUGIN_DIR)
cgda_add_plugin(toy simulator toy_plugin.cc)
target_link_libraries(cgda_plugin_toy PRIVATE cgda_toy)
set_target_properties(cgda_plugin_toy PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/cgda/test-plugins)
