# Robot plugin "teo": the TEO humanoid over DDS (docs/topics.md).
add_library(cgda_teo_core STATIC teo_driver.cc teo_options.cc teo_samples.cc velocity_limited_path.cc)
target_include_directories(cgda_teo_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgda_teo_core PUBLIC cgda cgda_dds PRIVATE cgda_warnings fmt::fmt)
set_target_properties(cgda_teo_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

cgda_add_plugin(teo robot plugin.cc)
target_link_libraries(cgda_plugin_teo PRIVATE cgda_teo_core)
# Fast DDS keeps process-wide threads and singletons (logging, shared-memory
# watchdog) after the last participant is deleted: never unload it with the
# plugin. nodelete on the plugin keeps it and its libraries mapped.
target_link_options(cgda_plugin_teo PRIVATE -Wl,-z,nodelete)

if(CGDA_BUILD_TESTS)
  cgda_add_test(teo_test SOURCES test/teo_test.cc test/teo_one_writer_test.cc test/velocity_limited_path_test.cc
    LIBS cgda_teo_core)
  add_dependencies(teo_test cgda_plugin_teo)
endif()
