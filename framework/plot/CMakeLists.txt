# Line charts as PNG (OpenCV drawing), for cgda-experiment's figures.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(cgda_plot STATIC plot.cc)
target_include_directories(cgda_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cgda_plot PUBLIC cgda PRIVATE cgda_warnings fmt::fmt opencv_core opencv_imgproc opencv_imgcodecs)
