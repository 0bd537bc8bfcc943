# Scenario files, initial states, outputs and the command line.
add_library(trayseg_app STATIC
  accuracy.cpp
  lammps_peer.cpp
  analyze.cpp
  bench.cpp
  checkpoint.cpp
  compare.cpp
  depletion.cpp
  dump.cpp
  guard.cpp
  export_lammps.cpp
  initial_state.cpp
  plot.cpp
  run.cpp
  run_folder.cpp
  scenario.cpp
  stability.cpp
  sweep.cpp
)
target_include_directories(trayseg_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Checkpoints record the version that wrote them (app/checkpoint.cpp).
target_compile_definitions(trayseg_app PRIVATE TRAYSEG_VERSION="${PROJECT_VERSION}")
target_link_libraries(trayseg_app PUBLIC
  trayseg_physics
  trayseg_render
  box2d::box2d
  Eigen3::Eigen
  opencv_core
  tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json
  CLI11::CLI11
)

add_executable(trayseg main.cpp)
target_link_libraries(trayseg PRIVATE trayseg_app)
# The binary at the top of the build folder: build/trayseg.
set_target_properties(trayseg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
