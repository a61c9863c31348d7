# The experiment behind cgda-experiment (cgda/experiment.h): its runs, one
# after another or side by side on a TBB pipeline, the table and the plots.
find_package(TBB REQUIRED)
add_library(cgda_experiment STATIC runs.cc table.cc figures.cc grid.cc)
target_include_directories(cgda_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cgda_experiment PUBLIC cgda PRIVATE cgda_plot cgda_warnings fmt::fmt TBB::tbb)
