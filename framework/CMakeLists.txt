# libcgda: the model, plugin interfaces and loader, config, transport helpers,
# run reports; and the apps (one apps/NAME.cc per executable NAME).
file(GLOB CGDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(cgda SHARED ${CGDA_SOURCES})
add_library(cgda::cgda ALIAS cgda)
target_include_directories(cgda PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# cgda/abi.h: the hash of the interface headers plugins are checked against
# (CgdaAbi.cmake). Configure runs again whenever one of them changes.
include(CgdaAbi)
set(CGDA_INTERFACE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/dds/include
    ${PROJECT_SOURCE_DIR}/idl)
set(CGDA_INTERFACE_DIRS ${CGDA_INTERFACE_DIRS} PARENT_SCOPE)
foreach(_dir IN LISTS CGDA_INTERFACE_DIRS)
  file(GLOB_RECURSE _interface_files CONFIGURE_DEPENDS ${_dir}/*.h ${_dir}/*.idl)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_interface_files})
endforeach()
cgda_write_abi_header(${PROJECT_BINARY_DIR}/generated/include/cgda/abi.h ${CGDA_INTERFACE_DIRS})
# TBB: the threads that evaluate a generation's candidates at once
# (cgda/evolution.h, [optimizer] threads).
find_package(TBB REQUIRED)
target_link_libraries(cgda
  PUBLIC Eigen3::Eigen Boost::headers Boost::filesystem ${CMAKE_DL_LIBS} Threads::Threads
  PRIVATE cgda_warnings tomlplusplus::tomlplusplus fmt::fmt TBB::tbb ${urdfdom_LIBRARIES})
# urdfdom stays private: cgda/kinematics.h only forward-declares its types.
target_include_directories(cgda SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(cgda PRIVATE
  CGDA_BUILD_PLUGIN_DIR="${CGDA_BUILD_PLUGIN_DIR}"
  CGDA_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
  CGDA_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${CGDA_INSTALL_PLUGIN_DIR}")
set_target_properties(cgda PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS cgda EXPORT cgdaTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/cgda DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/include/cgda/abi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cgda)

# The command line every tool shares (apps/cli.h): --version, usage errors.
add_library(cgda_cli INTERFACE)
target_include_directories(cgda_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_compile_definitions(cgda_cli INTERFACE CGDA_VERSION="${PROJECT_VERSION}")
target_link_libraries(cgda_cli INTERFACE CLI11::CLI11)

# Apps: apps/NAME.cc -> NAME, linked with libcgda and the CLI, fmt and JSON libraries.
file(GLOB CGDA_APPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cc)
foreach(app_src IN LISTS CGDA_APPS)
  get_filename_component(app ${app_src} NAME_WE)
  add_executable(${app} ${app_src})
  target_link_libraries(${app} PRIVATE cgda cgda_cli cgda_warnings CLI11::CLI11 fmt::fmt
                        nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

add_subdirectory(plot)
add_subdirectory(experiment)
add_subdirectory(view)
if(TARGET cgda-experiment)
  target_link_libraries(cgda-experiment PRIVATE cgda_experiment)
endif()

# The DDS transport (Fast DDS) is a library of its own so that no DDS type
# leaks into libcgda or the plugin interfaces that do not need it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt)
  add_subdirectory(dds)
endif()
# cgda-host publishes every run on DDS (cgda/progress; --no-dds switches it off).
if(TARGET cgda-host)
  target_link_libraries(cgda-host PRIVATE cgda_dds)
endif()
