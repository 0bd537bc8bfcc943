// Displacements (physics/analysis/displacement.cpp): the position difference
// of two states, the stroboscopic MSD and the choice of stroboscopic frames.
#include "physics/analysis/analysis.hpp"
#include "tests/helpers.hpp"
#include "tests/physics/analysis/states.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

namespace trayseg::test {
namespace {

TEST(Analysis, PositionDifferenceUsesTheMinimumImage) {
  DiscState a, b;
  add_disc(a, 0, 1, 0.1, 5, 0, 0);
  add_disc(b, 0, 1, 39.9, 5, 0, 0);
  add_disc(a, 1, 0.7, 10, 5, 0, 0);
  add_disc(b, 1, 0.7, 10.3, 5.4, 0, 0);
  const PositionDifference p = position_difference(a, b, kLx);
  EXPECT_NEAR(p.max, 0.5, 1e-12);
  EXPECT_NEAR(p.mean, 0.5 * (0.2 + 0.5), 1e-12);
  EXPECT_EQ(position_difference(a, a, kLx).max, 0.0);
  DiscState c = a;
  c.resize(1);
  EXPECT_THROW(position_difference(a, c, kLx), std::invalid_argument);
}

// Stroboscopic MSD --------------------------------------------------------------

TEST(StroboscopicMSD, UniformDriftGivesVTKSquared) {
  // Every moving disc drifts by (3, 0.1) cm per period and wraps through the
  // seam; after k periods MSD = |v T|^2 k^2 = 9.01 k^2. A fixed disc does not
  // count.
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(0, 1);
  DiscState d;
  for (int i = 0; i < 50; ++i) add_disc(d, i % 2, i % 2 ? 0.7 : 1.0, u(g) * kLx, 2 + 5 * u(g), 0, 0);
  d.fixed[7] = 1;
  StroboscopicMSD msd(kLx);
  for (int k = 0; k <= 30; ++k) {
    if (k > 0)
      for (std::size_t i = 0; i < d.size(); ++i) {
        if (d.fixed[i]) continue;
        d.x[i] = std::fmod(d.x[i] + 3.0, kLx);
        d.y[i] += 0.1;
      }
    msd.add(d);
    const MSDValue v = msd.value();
    const double want = 9.01 * k * k;
    EXPECT_NEAR(v.all, want, 1e-9 * (1 + want)) << "k = " << k;
    EXPECT_NEAR(v.big, want, 1e-9 * (1 + want));
    EXPECT_NEAR(v.small, want, 1e-9 * (1 + want));
  }
  EXPECT_EQ(msd.samples(), 31u);
  std::printf("measured: drift 3 cm/period for 30 periods (90 cm, over two seams): MSD %.6f cm^2 (want %.2f)\n",
              msd.value().all, 9.01 * 900);
  d.resize(49);
  EXPECT_THROW(msd.add(d), std::invalid_argument);
}

// Stroboscopic frames: dump frames 0.499998 s apart (0.5 s at dt = 6e-6,
// 83333 steps) at 12 Hz are 2.4e-5 periods short of whole periods each, and
// are taken for 120 frames (60 s); frames a quarter period off are not.
TEST(StroboscopicFrames, FramesOnWholeStepsNearWholePeriodsAreTaken) {
  std::vector<double> t;
  for (int k = 0; k <= 120; ++k) t.push_back(k * 83333 * 6e-6);
  EXPECT_EQ(stroboscopic_frames(t, 12.0).size(), t.size());
  EXPECT_TRUE(is_stroboscopic(0.499998, 0.0, 12.0));
  EXPECT_FALSE(is_stroboscopic(0.5 + 0.25 / 12, 0.0, 12.0));          // a quarter period off
  EXPECT_FALSE(is_stroboscopic(0.5 + 0.021 / 12, 0.0, 12.0));         // just beyond 0.02 periods
  EXPECT_TRUE(is_stroboscopic(0.5 + 0.019 / 12, 0.0, 12.0));
  EXPECT_TRUE(is_stroboscopic(1.0 + 0.25 / 12, 0.25 / 12, 12.0));     // from t_ref, not from 0
  // Every frame without a drive; none of unknown time with one.
  EXPECT_TRUE(is_stroboscopic(0.123, 0.0, 0.0));
  EXPECT_FALSE(is_stroboscopic(std::nan(""), 0.0, 12.0));
  // A quarter-period dump interval: every fourth frame.
  std::vector<double> q;
  for (int k = 0; k < 9; ++k) q.push_back(k * 0.25 / 12);
  EXPECT_EQ(stroboscopic_frames(q, 12.0), (std::vector<std::size_t>{0, 4, 8}));
}

}  // namespace
}  // namespace trayseg::test
