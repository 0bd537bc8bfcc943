// Head-on collisions: restitution e and contact time t_c of physics.md for
// the three pair types and the wall, over impact speeds 0.1 to 200 cm/s.
#include "physics/reference/reference_backend.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace trayseg::test {
namespace {

struct Collision {
  double e = 0;    // restitution measured from the velocities (1)
  double tc = 0;   // contact time from the overlap crossings, interpolated (s)
};

// Two discs (or a disc and the wall y = 0 when sb < 0) approaching head-on
// at relative speed v; drag, drive and noise are off.
Collision collide(int sa, int sb, double v, double dt) {
  Model m = frictionless(paper_model(dt, false, false));
  const double Da = sa == 0 ? 1.0 : 0.7, Db = sb == 0 ? 1.0 : 0.7;
  const DiscState d = head_on_pair(m, sa, sb, v, 0.01);  // 0.01 cm between surfaces
  ReferenceOptions opt;
  auto b = make_reference_backend(m, d, opt);
  DiscState s;
  auto overlap = [&]() {
    b->read_state(s);
    if (sb < 0) return Da / 2 - s.y[0];
    return (Da + Db) / 2 - std::abs(s.x[1] - s.x[0]);
  };
  double prev = overlap(), t_in = -1, t_out = -1;
  for (int k = 0; k < 10000000 && t_out < 0; ++k) {
    b->advance(1);
    const double now = overlap(), t = b->time();
    if (prev <= 0 && now > 0) t_in = t - dt * now / (now - prev);
    if (prev > 0 && now <= 0 && t_in >= 0) t_out = t - dt * now / (now - prev);
    prev = now;
  }
  b->advance(5);
  b->read_state(s);
  Collision c;
  c.e = sb < 0 ? s.vy[0] / v : (s.vx[1] - s.vx[0]) / v;
  c.tc = t_out - t_in;
  return c;
}

struct Case {
  int a, b;          // species, b = -1 for the wall
  double tc_paper;   // physics.md (ms)
};

class HeadOn : public ::testing::TestWithParam<std::tuple<Case, double>> {};

TEST_P(HeadOn, RestitutionAndContactTime) {
  const auto [c, v] = GetParam();
  const Model m = paper_model(6e-6, false, false);
  const PairCoefficients pc = c.b < 0 ? m.wall(c.a) : m.pair(c.a, c.b);
  const Collision r = collide(c.a, c.b, v, 6e-6);
  std::printf("measured: species %d vs %d at %g cm/s: e = %.5f, t_c = %.4f ms (law %.4f ms)\n", c.a,
              c.b, v, r.e, r.tc * 1e3, pc.contact_time * 1e3);
  EXPECT_NEAR(r.e, 0.800, 0.005) << "v = " << v;
  EXPECT_NEAR(r.tc, pc.contact_time, 0.01 * pc.contact_time) << "v = " << v;
  if (c.tc_paper > 0) {
    EXPECT_NEAR(pc.contact_time * 1e3, c.tc_paper, 0.005 * c.tc_paper);
    EXPECT_NEAR(r.tc * 1e3, c.tc_paper, 0.01 * c.tc_paper);
  }
}

std::string case_name(const ::testing::TestParamInfo<std::tuple<Case, double>>& info) {
  const char* names[] = {"big", "small"};
  const Case c = std::get<0>(info.param);
  const double v = std::get<1>(info.param);
  return std::string(names[c.a]) + "_" + (c.b < 0 ? "wall" : names[c.b]) + "_v" +
         std::to_string(int(v * 10)) + "mm_per_s";
}

INSTANTIATE_TEST_SUITE_P(
    PairsAndWall, HeadOn,
    ::testing::Combine(::testing::Values(Case{0, 0, 4.98}, Case{0, 1, 1.202}, Case{1, 1, 0.863},
                                         Case{0, -1, 0}, Case{1, -1, 0}),
                       ::testing::Values(0.1, 10.0, 200.0)),
    case_name);

TEST(ContactLaw, CoefficientsOfPhysicsMd) {
  const Model m = paper_model(6e-6, false, false);
  EXPECT_NEAR(m.pair(0, 0).gamma_meff, 44.8, 0.05);
  EXPECT_NEAR(m.pair(0, 1).gamma_meff, 10.8, 0.05);
  EXPECT_NEAR(m.pair(1, 1).gamma_meff, 7.76, 0.005);
  EXPECT_EQ(std::lround(m.pair(1, 1).contact_time / 6e-6), 144);
}

// At the warning threshold dt = t_c/20 the law still holds to 2%.
TEST(ContactLaw, CoarseStepStaysClose) {
  const Model m = paper_model(6e-6, false, false);
  const double dt = m.pair(1, 1).contact_time / 20;
  const Collision r = collide(1, 1, 10.0, dt);
  EXPECT_NEAR(r.e, 0.8, 0.016);
  EXPECT_NEAR(r.tc, m.pair(1, 1).contact_time, 0.02 * m.pair(1, 1).contact_time);
}

}  // namespace
}  // namespace trayseg::test
