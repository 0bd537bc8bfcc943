// The failure guard of the run loop (app/driver/guard.hpp): a state that is
// not finite, a disc beyond a wall or outside [0, Lx), an overlap above the
// bound; each trip names the disc, and its message the step, the backend and
// the likely cause.
#include "app/driver/guard.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>

namespace trayseg::test {
namespace {

DiscState two_discs(const Model& m) {
  DiscState d;
  add_disc(d, 0, 1.0, 10.0, 10.0, 1.0, 0.0);
  add_disc(d, 1, 0.7, 20.0, 5.0, 0.0, 1.0);
  (void)m;
  return d;
}

TEST(Guard, AcceptsAHealthyState) {
  const Model m = paper_model(6e-6, true, true);
  const DiscState d = two_discs(m);
  EXPECT_FALSE(check_state(d, m, "reference", GuardLimits{}).has_value());
  EXPECT_FALSE(check_overlap(d, m, "reference", 0.01, GuardLimits{}).has_value());
}

TEST(Guard, NamesTheDiscThatIsNotFinite) {
  const Model m = paper_model(6e-6, true, true);
  DiscState d = two_discs(m);
  d.vy[1] = std::numeric_limits<double>::quiet_NaN();
  const auto t = check_state(d, m, "reference", GuardLimits{});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->disc, 1u);
  EXPECT_NE(t->what.find("vy = nan"), std::string::npos) << t->what;
  const std::string msg = describe(*t, d, 1234, 0.5, "reference");
  for (const char* w : {"disc 1 ", "dump id 2", "small", "step 1234", "backend reference", "likely cause"})
    EXPECT_NE(msg.find(w), std::string::npos) << msg;
  std::printf("measured: guard message: %s\n", msg.c_str());
}

TEST(Guard, DiscBeyondAWall) {
  const Model m = paper_model(1e-3, true, true);
  DiscState d = two_discs(m);
  d.y[0] = m.Ly + 0.2;
  const auto t = check_state(d, m, "box2d", GuardLimits{});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->disc, 0u);
  EXPECT_NE(t->what.find("beyond the wall y = 20"), std::string::npos) << t->what;
  EXPECT_NE(t->cause.find("box2d.dt"), std::string::npos) << t->cause;
  d.y[0] = -0.01;
  EXPECT_TRUE(check_state(d, m, "box2d", GuardLimits{}).has_value());
  d.y[0] = 5;
  d.x[0] = m.Lx;  // not wrapped: a backend defect
  const auto u = check_state(d, m, "box2d", GuardLimits{});
  ASSERT_TRUE(u.has_value());
  EXPECT_NE(u->what.find("outside [0, Lx"), std::string::npos) << u->what;
}

TEST(Guard, OverlapAboveTheBoundFindsThePair) {
  const Model m = paper_model(6e-6, true, true);
  DiscState d = two_discs(m);
  add_disc(d, 1, 0.7, 20.3, 5.0, 0.0, -1.0);  // overlaps disc 1 by 0.4 cm = 0.57 D
  const auto t = check_overlap(d, m, "reference", 0.57, GuardLimits{});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->disc, 1u);
  EXPECT_NE(t->what.find("overlaps disc 2"), std::string::npos) << t->what;
  EXPECT_NE(t->cause.find("contact.kn"), std::string::npos) << t->cause;  // dt is fine: soft contacts
  // Under the bound, or with a compressed start allowed more: no trip.
  EXPECT_FALSE(check_overlap(d, m, "reference", 0.49, GuardLimits{}).has_value());
  EXPECT_EQ(guard_limits(0.05).max_overlap, 0.5);
  EXPECT_EQ(guard_limits(0.4).max_overlap, 0.8);
  EXPECT_FALSE(check_overlap(d, m, "reference", 0.57, guard_limits(0.4)).has_value());
  // A coarse dt is named as the cause.
  const Model coarse = paper_model(2e-4, true, true);
  const auto c = check_overlap(d, coarse, "reference", 0.57, GuardLimits{});
  ASSERT_TRUE(c.has_value());
  EXPECT_NE(c->cause.find("dt too large for this density: run.dt = 0.0002"), std::string::npos) << c->cause;
  // Across the seam too (minimum image in x).
  DiscState e;
  add_disc(e, 0, 1.0, 0.2, 10.0, 0, 0);
  add_disc(e, 0, 1.0, 39.6, 10.0, 0, 0);  // 0.6 cm apart through the seam: overlap 0.4 D
  add_disc(e, 0, 1.0, 20.0, 10.0, 0, 0);
  const auto f = check_overlap(e, m, "reference", 0.9, GuardLimits{});
  ASSERT_TRUE(f.has_value());
  EXPECT_NE(f->what.find("by 0.4 "), std::string::npos) << f->what;
}

}  // namespace
}  // namespace trayseg::test
