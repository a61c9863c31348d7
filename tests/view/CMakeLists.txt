# cgda-view: the replay, the server, and the page in headless Chromium.
cgda_add_test(view_test SOURCES view_test.cc LIBS cgda_view opencv_imgcodecs opencv_imgproc fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(view_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/framework)
add_dependencies(view_test cgda-view cgda-world cgda-host)
