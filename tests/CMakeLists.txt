# Framework suites: tests/framework/*_test.cc, one executable each.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/framework/*_test.cc)
foreach(_src IN LISTS _tests)
  get_filename_component(_name ${_src} NAME_WE)
  cgda_add_test(${_name} SOURCES ${_src} LIBS tomlplusplus::tomlplusplus cgda_plot cgda_experiment opencv_imgcodecs fmt::fmt
                nlohmann_json::nlohmann_json)
endforeach()
# tools_test runs every tool (framework/apps, framework/dds/apps, the DDS benchmark) and checks --version.
target_compile_definitions(tools_test PRIVATE CGDA_VERSION="${PROJECT_VERSION}")
# ... and cgda-experiment under mpirun, when it was built with MPI.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(tools_test PRIVATE CGDA_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
foreach(_sub plugins toy e2e sdk docs robustness view)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_sub}/CMakeLists.txt)
    add_subdirectory(${_sub})
  endif()
endforeach()
