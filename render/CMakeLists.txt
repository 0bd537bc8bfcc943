# Offscreen rendering with OpenCV: frames and mp4 video.
add_library(trayseg_render STATIC
  renderer.cpp
  video.cpp
)
target_include_directories(trayseg_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trayseg_render PUBLIC trayseg_physics ${OpenCV_LIBS})
