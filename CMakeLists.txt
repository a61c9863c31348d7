cmake_minimum_required(VERSION 3.25)
project(cgda VERSION 0.1.0 DESCRIPTION "Continuous Goal-Directed Actions: a plugin framework" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CGDA_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(CGDA_BUILD_TESTS "Build the test suites" ON)
option(CGDA_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CGDA_FUZZ "Build the libFuzzer targets of tests/fuzz, the whole build instrumented (clang only; scripts/fuzz.sh)" OFF)
if(CGDA_FUZZ)
  include(tests/fuzz/fuzz_flags.cmake)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Plugins land in one folder of the build tree, which the loader searches.
set(CGDA_BUILD_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/cgda/plugins)
set(CGDA_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/cgda/plugins)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Where the public demonstrations and the reference TEO model live (read, never copied).
get_filename_component(_cgda_shared_default "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(CGDA_SHARED_DIR "${_cgda_shared_default}" CACHE PATH "Folder holding datasets/, models/ and papers/")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# The kinematics of the SDK (cgda/kinematics.h) read URDF files.
find_package(urdfdom REQUIRED)

# Warnings for the project's own code (never for generated DDS code).
add_library(cgda_warnings INTERFACE)
target_compile_options(cgda_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       $<$<BOOL:${CGDA_WERROR}>:-Werror>
                       # GCC 12 reports false -Wrestrict overlaps inside libstdc++ for
                       # `"literal" + std::string` at -O2/-O3 (GCC bug 105329).
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/framework/cmake)
include(CgdaPlugin)
include(CgdaTesting)
include(CgdaReferencePlugin)

if(CGDA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(framework)
# Every folder under plugins/ with a CMakeLists.txt is a plugin (or a set of them).
file(GLOB _plugin_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/plugins/*)
foreach(_dir IN LISTS _plugin_dirs)
  if(EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
if(EXISTS ${PROJECT_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
endif()
if(CGDA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# The fuzz targets: replayed on their corpus by ctest, fuzzed with CGDA_FUZZ.
if(CGDA_BUILD_TESTS OR CGDA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install: headers, libcgda, plugins, IDL, apps, configs and a CMake package
# (find_package(cgda) -> cgda::cgda and cgda_add_plugin()).
include(CMakePackageConfigHelpers)
install(EXPORT cgdaTargets NAMESPACE cgda:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cgda)
configure_package_config_file(framework/cmake/cgdaConfig.cmake.in ${PROJECT_BINARY_DIR}/cgdaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cgda)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cgdaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cgdaConfig.cmake ${PROJECT_BINARY_DIR}/cgdaConfigVersion.cmake
  framework/cmake/CgdaPlugin.cmake framework/cmake/CgdaAbi.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cgda)
install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cgda/idl FILES_MATCHING PATTERN "*.idl")
# cgda::dds (and the generated types, cgda::idl) for plugins that talk DDS
# themselves, as the teo robot does; find_package(cgda) offers them when
# Fast DDS is found.
if(TARGET cgda_dds AND TARGET cgda_idl)
  target_include_directories(cgda_idl SYSTEM INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(cgda_dds PROPERTIES EXPORT_NAME dds)
  set_target_properties(cgda_idl PROPERTIES EXPORT_NAME idl)
  install(TARGETS cgda_dds cgda_idl EXPORT cgdaDdsTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT cgdaDdsTargets NAMESPACE cgda:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cgda)
endif()
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cgda/configs)
