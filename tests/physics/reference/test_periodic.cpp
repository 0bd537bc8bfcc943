// Periodic x: a collision across the seam equals the same collision in the
// bulk, and total x-momentum is conserved when drag, drive and noise are off.
#include "physics/reference/reference_backend.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

namespace trayseg::test {
namespace {

DiscState run_pair(double x_left, double Lx, std::uint64_t steps) {
  const Model m = frictionless(paper_model(6e-6, false, false));
  DiscState d;
  // A big disc moving right into a small one at rest, 0.02 cm apart.
  add_disc(d, 0, 1.0, x_left, 10.0, 50.0, 3.0);
  double xs = x_left + 0.5 + 0.35 + 0.02;
  if (xs >= Lx) xs -= Lx;
  add_disc(d, 1, 0.7, xs, 10.2, 0.0, 0.0);
  auto b = make_reference_backend(m, d, ReferenceOptions{});
  b->advance(steps);
  DiscState s;
  b->read_state(s);
  return s;
}

TEST(Periodic, CollisionAcrossSeamEqualsBulk) {
  const std::uint64_t steps = 2000;  // 12 ms: contact (1.2 ms) and separation
  const DiscState bulk = run_pair(20.0, 40.0, steps);
  const DiscState seam = run_pair(39.2, 40.0, steps);  // the small disc starts across x = 0
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(seam.vx[i], bulk.vx[i], 1e-9 * 50) << "disc " << i;
    EXPECT_NEAR(seam.vy[i], bulk.vy[i], 1e-9 * 50) << "disc " << i;
  }
  // They did collide: the small disc moves.
  EXPECT_GT(bulk.vx[1], 10.0);
  const Model m = frictionless(paper_model(6e-6, false, false));
  EXPECT_NEAR(total_px(seam, m), 50.0, 1e-10);
}

TEST(Periodic, GasConservesMomentum) {
  const Model m = frictionless(paper_model(2e-5, false, false));
  DiscState d;
  // 10 rows of 20 discs, 2 cm apart along x, with velocities that make them
  // collide often and cross the seam.
  for (int k = 0; k < 200; ++k) {
    const double x = 0.2 * k, y = 1.0 + 2.0 * (k % 10);
    add_disc(d, k % 2, k % 2 ? 0.7 : 1.0, x, y, 30.0 * std::sin(1.7 * k), 20.0 * std::cos(2.3 * k));
  }
  auto b = make_reference_backend(m, d, ReferenceOptions{1, 0.15});
  DiscState s;
  b->read_state(s);
  const double p0 = total_px(s, m);
  double pscale = 0;
  for (std::size_t i = 0; i < s.size(); ++i) pscale += m.species[s.species[i]].mass * std::abs(s.vx[i]);
  b->advance(50000);  // 1 s: many collisions, many seam crossings
  b->read_state(s);
  EXPECT_NEAR(total_px(s, m), p0, 1e-12 * pscale * 50000);
  EXPECT_NEAR(total_px(s, m), p0, 1e-9 * pscale);
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_GE(s.x[i], 0.0);
    ASSERT_LT(s.x[i], 40.0);
    ASSERT_GT(s.y[i], 0.0);
    ASSERT_LT(s.y[i], 20.0);
  }
}

}  // namespace
}  // namespace trayseg::test
