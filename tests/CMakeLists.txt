# One executable; the files mirror the source tree (physics/, app/, render/).
add_executable(trayseg_tests
  # physics/model: the contact law, the tray drive (eq. 5), the noise
  physics/model/test_contact.cpp
  physics/model/test_free_disc.cpp
  physics/model/test_noise.cpp
  # physics/reference: the reference backend
  physics/reference/test_periodic.cpp
  physics/reference/test_spin_barrier.cpp
  physics/reference/test_cache_aligned.cpp
  physics/reference/test_diagnostics.cpp
  physics/reference/test_determinism.cpp
  physics/reference/test_first_half_lanes.cpp
  # physics/box2d
  physics/box2d/test_box2d.cpp
  physics/box2d/test_box2d_checkpoint.cpp
  # physics/setup: packing
  physics/setup/test_packing.cpp
  # physics/analysis: the measures
  physics/analysis/test_order_stripes.cpp
  physics/analysis/test_pair_correlation.cpp
  physics/analysis/test_clusters_interface.cpp
  physics/analysis/test_displacement.cpp
  physics/analysis/test_mean_force.cpp
  physics/analysis/test_stripe_measures.cpp
  physics/analysis/test_stationarity.cpp
  # app/io: file formats
  app/io/test_scenario.cpp
  app/io/test_dump.cpp
  app/io/test_checkpoint.cpp
  # app/setup
  app/setup/test_resources.cpp
  # app/driver: the simulation driver, the guard, signals and resume
  app/driver/test_driver.cpp
  app/driver/test_guard.cpp
  app/driver/test_reliability.cpp
  # app/studies
  app/studies/test_accuracy.cpp
  app/studies/test_analyze.cpp
  app/studies/test_bench.cpp
  app/studies/test_compare.cpp
  app/studies/test_depletion.cpp
  app/studies/test_sweep.cpp
  app/studies/test_sweep_classes.cpp
  app/studies/test_stability.cpp
  app/studies/test_lammps_peer.cpp
  app/studies/test_export_lammps.cpp
  # app/util
  app/util/test_parallel.cpp
  # app/cli: the command line, the run command's refusals
  app/cli/test_cli.cpp
  app/cli/test_run.cpp
  # render: frames and videos
  render/test_render.cpp
  render/test_video.cpp
)
target_link_libraries(trayseg_tests PRIVATE trayseg_app GTest::gtest_main)
target_compile_definitions(trayseg_tests PRIVATE
  TRAYSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRAYSEG_BINARY="$<TARGET_FILE:trayseg>")
add_dependencies(trayseg_tests trayseg)
include(GoogleTest)
gtest_discover_tests(trayseg_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
