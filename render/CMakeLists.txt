# All drawing: frames and mp4 video with OpenCV, plots with gnuplot.
add_library(trayseg_render STATIC
  compare_frames.cpp
  plot.cpp
  renderer.cpp
  video.cpp
)
target_include_directories(trayseg_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trayseg_render PUBLIC trayseg_physics ${OpenCV_LIBS})
