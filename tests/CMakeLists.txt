add_executable(trayseg_tests
  test_contact.cpp
  test_free_disc.cpp
  test_noise.cpp
  test_periodic.cpp
  test_determinism.cpp
  test_scenario.cpp
  test_resources.cpp
  test_packing.cpp
  test_box2d.cpp
  test_render.cpp
  test_compare.cpp
  test_analysis.cpp
  test_stripe_measures.cpp
  test_sweep_classes.cpp
  test_depletion.cpp
  test_sweep.cpp
  test_stability.cpp
  test_checkpoint.cpp
  test_reliability.cpp
  test_lammps.cpp
  test_accuracy.cpp
  test_driver.cpp
  test_cli.cpp
)
target_link_libraries(trayseg_tests PRIVATE trayseg_app GTest::gtest_main)
target_compile_definitions(trayseg_tests PRIVATE
  TRAYSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRAYSEG_BINARY="$<TARGET_FILE:trayseg>")
add_dependencies(trayseg_tests trayseg)
include(GoogleTest)
gtest_discover_tests(trayseg_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
