# Test-only plugins: one of each kind (a toy world where the feature "reach"
# is the sum of the joint angles; an object type the simbody simulator
# loads), plus broken libraries for the loader's error paths. They go to
# their own folder, never the real plugin folder, and are never installed.
unset(CGDA_BUILD_PLUGIN_DIR)
unset(CGDA_INSTALL_PLUGIN_DIR)
set(CGDA_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/cgda/test-plugins)

function(cgda_add_test_plugin name kind source)
  cgda_add_plugin(${name} ${kind} ${source})
  set_target_properties(cgda_plugin_${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CGDA_TEST_PLUGIN_DIR})
  target_link_libraries(cgda_plugin_${name} PRIVATE fmt::fmt)
  add_dependencies(cgda_test_plugins cgda_plugin_${name})
endfunction()

add_custom_target(cgda_test_plugins)
cgda_add_test_plugin(testfeature feature test_feature.cc)
cgda_add_test_plugin(testsimulator simulator test_simulator.cc)
cgda_add_test_plugin(testrobot robot test_robot.cc)
cgda_add_test_plugin(testoptimizer optimizer test_optimizer.cc)
cgda_add_test_plugin(teststrategy strategy test_strategy.cc)
cgda_add_test_plugin(touch_counter object test_object.cc)
cgda_add_test_plugin(throwing feature throwing_feature.cc)
# Broken on purpose: a record with another ABI version, no record at all, and
# a record without the describe function.
cgda_add_test_plugin(badabi feature bad_abi.cc)
cgda_add_test_plugin(norecord feature no_record.cc)
cgda_add_test_plugin(nodescribe feature no_describe.cc)
cgda_add_test_plugin(badcompiler feature bad_compiler.cc)
# Built against a copy of the interface headers with feature.h changed, and
# the cgda/abi.h those headers give: the record's interface hash differs.
set(_changed ${CMAKE_CURRENT_BINARY_DIR}/changed_headers)
file(REMOVE_RECURSE ${_changed})
file(COPY ${PROJECT_SOURCE_DIR}/framework/include/cgda DESTINATION ${_changed})
file(APPEND ${_changed}/cgda/feature.h "\n// changed: as in a plugin built against another cgda\n")
set(_changed_dirs ${CGDA_INTERFACE_DIRS})
list(TRANSFORM _changed_dirs REPLACE "^${PROJECT_SOURCE_DIR}/framework/include$" "${_changed}")
cgda_write_abi_header(${_changed}/cgda/abi.h ${_changed_dirs})
cgda_add_test_plugin(changedabi feature changed_abi.cc)
target_include_directories(cgda_plugin_changedabi BEFORE PRIVATE ${_changed})

# The suites that load these (and run cgda-host) need them built first.
foreach(_t plugin_loader_test host_test simbody_test tools_test)
  if(TARGET ${_t})
    add_dependencies(${_t} cgda_test_plugins)
  endif()
endforeach()
if(TARGET host_test AND TARGET cgda-host)
  add_dependencies(host_test cgda-host)
endif()
if(TARGET tools_test AND TARGET cgda-experiment)
  add_dependencies(tools_test cgda-experiment)
endif()
