# The physics: the model and its force laws (model/), the backends
# (reference/, box2d/), initial packings (setup/) and the measures (analysis/).
add_library(trayseg_physics STATIC
  analysis/clusters_interface.cpp
  analysis/displacement.cpp
  analysis/mean_force.cpp
  analysis/order_stripes.cpp
  analysis/pair_correlation.cpp
  analysis/stationarity.cpp
  analysis/stripe_profile.cpp
  box2d/box2d_backend.cpp
  box2d/box2d_checkpoint.cpp
  box2d/box2d_diagnostics.cpp
  box2d/box2d_step.cpp
  reference/first_half_lanes.cpp
  reference/neighbor_list.cpp
  reference/reference_backend.cpp
  reference/reference_lists.cpp
  reference/reference_state.cpp
  reference/reference_sweep.cpp
  reference/step_profile.cpp
  reference/threads.cpp
  setup/hard_disc_growth.cpp
  setup/packing.cpp
)
target_include_directories(trayseg_physics PUBLIC ${PROJECT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(trayseg_physics PUBLIC Threads::Threads box2d::box2d)
# The SIMD first half of the reference step: the scalar loop's bits on every
# instruction set, so no fused multiply-add (first_half_lanes.hpp).
set_source_files_properties(reference/first_half_lanes.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_link_libraries(trayseg_physics PUBLIC hwy::hwy)
