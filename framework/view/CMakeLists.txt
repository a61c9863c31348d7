# cgda-view: the browser viewer (docs/viewer.md). Its page is static files
# (web/), installed beside the tools; three.js is Debian's libjs-three.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Boost REQUIRED)

add_library(cgda_view STATIC src/scene_json.cc src/replay.cc src/server.cc src/snapshot.cc src/live.cc)
target_include_directories(cgda_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cgda_view PUBLIC cgda cgda_dds nlohmann_json::nlohmann_json Boost::boost
                      PRIVATE cgda_warnings fmt::fmt ${OpenCV_LIBS})
set_target_properties(cgda_view PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(CGDA_VIEW_INSTALL_WEB_DIR ${CMAKE_INSTALL_DATADIR}/cgda/view)
add_executable(cgda-view cgda-view.cc)
target_link_libraries(cgda-view PRIVATE cgda_view cgda_cli cgda_warnings fmt::fmt)
# The DDS tools' shared command line (--domain, --security-dir, --identity).
target_include_directories(cgda-view PRIVATE ${PROJECT_SOURCE_DIR}/framework/dds/apps)
target_compile_definitions(cgda-view PRIVATE
  CGDA_VIEW_SOURCE_WEB="${CMAKE_CURRENT_SOURCE_DIR}/web"
  CGDA_VIEW_INSTALLED_WEB="${CMAKE_INSTALL_PREFIX}/${CGDA_VIEW_INSTALL_WEB_DIR}")
install(TARGETS cgda-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY web/ DESTINATION ${CGDA_VIEW_INSTALL_WEB_DIR})
