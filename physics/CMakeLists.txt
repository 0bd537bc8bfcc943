# The physics: contact law, tray bath, neighbour list, packing, backends.
add_library(trayseg_physics STATIC
  analysis.cpp
  box2d_backend.cpp
  neighbor_list.cpp
  packing.cpp
  reference_backend.cpp
)
target_include_directories(trayseg_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(trayseg_physics PUBLIC Threads::Threads box2d::box2d)
