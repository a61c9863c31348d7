# The out-of-tree plugin test: install cgda into a temporary prefix, build
# docs/plugin-template against the installed package only, run its test, and
# run cgda-host with a config that uses the new plugin to completion.
add_test(NAME sdk.out_of_tree_plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(sdk.out_of_tree_plugin PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
