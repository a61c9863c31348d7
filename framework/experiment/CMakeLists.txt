# The experiment behind cgda-experiment (cgda/experiment.h): its runs, one
# after another or side by side on a TBB pipeline, or over the ranks of an
# MPI job; the table, the plots and grids of options.
find_package(TBB REQUIRED)
find_package(MPI COMPONENTS CXX)
add_library(cgda_experiment STATIC runs.cc table.cc figures.cc grid.cc report_json.cc)
target_include_directories(cgda_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cgda_experiment PUBLIC cgda PRIVATE cgda_plot cgda_warnings fmt::fmt TBB::tbb
                      nlohmann_json::nlohmann_json)
if(MPI_CXX_FOUND)
  target_sources(cgda_experiment PRIVATE mpi.cc)
  target_link_libraries(cgda_experiment PRIVATE MPI::MPI_CXX)
  message(STATUS "cgda-experiment: MPI path on (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE}): runs spread over the ranks of mpirun")
else()
  target_sources(cgda_experiment PRIVATE no_mpi.cc)
  message(STATUS "cgda-experiment: MPI path off (no MPI found; install libopenmpi-dev): one process only")
endif()
