# Scenario and run-folder files (io/), initial states (setup/), the run
# driver (driver/), the studies (studies/) and the command line (cli/).
add_library(trayseg_app STATIC
  cli/accuracy.cpp
  cli/analyze.cpp
  cli/bench.cpp
  cli/commands.cpp
  cli/compare.cpp
  cli/depletion.cpp
  cli/export_lammps.cpp
  cli/option_checks.cpp
  cli/parse.cpp
  cli/render.cpp
  cli/resume.cpp
  cli/run.cpp
  cli/stability.cpp
  cli/sweep.cpp
  cli/version.cpp
  driver/backend_factory.cpp
  driver/guard.cpp
  driver/run.cpp
  driver/run_observers.cpp
  driver/signals.cpp
  driver/simulation.cpp
  io/checkpoint.cpp
  io/dump.cpp
  io/output_folder.cpp
  io/run_folder.cpp
  io/scenario.cpp
  io/series.cpp
  io/summary.cpp
  io/tracked_file.cpp
  setup/initial_state.cpp
  setup/resources.cpp
  setup/scenario_checks.cpp
  studies/accuracy.cpp
  studies/accuracy_cases.cpp
  studies/accuracy_cost.cpp
  studies/accuracy_errors.cpp
  studies/accuracy_report.cpp
  studies/accuracy_statistical.cpp
  studies/analyze.cpp
  studies/analyze_output.cpp
  studies/bench.cpp
  studies/bench_glue.cpp
  studies/bench_lammps.cpp
  studies/bench_scale.cpp
  studies/compare.cpp
  studies/compare_lanes.cpp
  studies/compare_report.cpp
  studies/compare_video.cpp
  studies/depletion.cpp
  studies/export_lammps.cpp
  studies/frame_measures.cpp
  studies/lammps_peer.cpp
  studies/stability.cpp
  studies/sweep.cpp
)
target_include_directories(trayseg_app PUBLIC ${PROJECT_SOURCE_DIR})
# Checkpoints record the version that wrote them (app/io/checkpoint.cpp).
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

add_executable(trayseg cli/main.cpp)
target_link_libraries(trayseg PRIVATE trayseg_app)
# The binary at the top of the build folder: build/trayseg.
set_target_properties(trayseg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The Python module (top-level option TRAYSEG_PYTHON).
if(TRAYSEG_PYTHON)
  add_subdirectory(python)
endif()
