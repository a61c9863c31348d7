# Line charts for cgda-experiment's figures, one layout drawn by two
# writers: PNG (OpenCV drawing, a preview) and SVG (written as text: vector,
# real fonts, the figure to print). No plotting library: the charts are
# lines, bands, rings and marks, which this draws in a few hundred lines, and
# the build needs nothing beyond OpenCV, which it has already.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(cgda_plot STATIC plot.cc)
target_include_directories(cgda_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cgda_plot PUBLIC cgda PRIVATE cgda_warnings fmt::fmt opencv_core opencv_imgproc opencv_imgcodecs)
