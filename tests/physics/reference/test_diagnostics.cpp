// The reference backend's diagnostics: the force on a disc held fixed and
// the wall pressure, each the momentum it took over the elapsed time.
#include "physics/reference/reference_backend.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

namespace trayseg::test {
namespace {

// A disc held fixed is an infinite mass: a small disc bounces off it with
// e = 0.8, the fixed disc does not move, and the time-averaged force on it
// times the elapsed time is the momentum it took, M_s v (1 + e).
TEST(FixedDisc, IsAnInfiniteMassAndReportsItsForce) {
  const Model m = frictionless(paper_model(6e-6, false, false));
  DiscState d;
  add_disc(d, 0, 1.0, 20.0, 10.0, 0.0, 0.0);
  add_disc(d, 1, 0.7, 20.0 - 0.85 - 0.01, 10.0, 10.0, 0.0);
  d.fixed[0] = 1;
  auto b = make_reference_backend(m, d, ReferenceOptions{});
  b->take_diagnostics();
  b->advance(2000);  // 12 ms: approach (1 ms), contact, separation
  const Diagnostics diag = b->take_diagnostics();
  DiscState s;
  b->read_state(s);
  EXPECT_EQ(s.x[0], 20.0);
  EXPECT_EQ(s.y[0], 10.0);
  EXPECT_NEAR(-s.vx[1] / 10.0, 0.8, 0.005);
  ASSERT_EQ(diag.fixed_index.size(), 1u);
  EXPECT_EQ(diag.fixed_index[0], 0u);
  const double impulse = diag.fixed_force_x[0] * diag.elapsed;
  EXPECT_NEAR(impulse, m.species[1].mass * (10.0 - s.vx[1]), 1e-6);
  EXPECT_NEAR(impulse, 0.03 * 10.0 * 1.8, 0.03 * 10.0 * 0.005);
}

// Wall pressure: a disc hitting the wall at speed v_in and leaving at v_out
// gives it the impulse M (v_in + v_out); the diagnostics average the wall
// force over the interval, so force times elapsed time is that impulse.
TEST(Walls, PressureIsTheMomentumFlux) {
  const Model m = frictionless(paper_model(6e-6, false, false));
  DiscState d;
  add_disc(d, 1, 0.7, 20.0, 0.35 + 0.01, 0.0, -10.0);  // hits the bottom wall first
  auto b = make_reference_backend(m, d, ReferenceOptions{});
  b->take_diagnostics();
  b->advance(1000);  // 6 ms: one bounce on the bottom wall, none on the top
  const Diagnostics diag = b->take_diagnostics();
  DiscState s;
  b->read_state(s);
  EXPECT_NEAR(diag.wall_force_bottom * diag.elapsed, 0.03 * (10.0 + s.vy[0]), 1e-9);
  EXPECT_EQ(diag.wall_force_top, 0.0);
}

}  // namespace
}  // namespace trayseg::test
