// Analysis measures (physics/analysis.hpp) on states whose answer is known:
// hand-made stripes, shuffled labels, an ideal gas, layers; the neighbour
// search against brute force, across the periodic seam.
#include "analysis.hpp"
#include "helpers.hpp"
#include "initial_state.hpp"
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace trayseg::test {
namespace {

constexpr double kLx = 40, kLy = 20;

// n_stripes stripes of big discs (D = 1, square lattice of spacing 1.05 cm,
// `columns` columns each) perpendicular to x, small discs (D = 0.7, lattice
// 0.75 cm) in between, `gap` (cm) of centre distance between the last big
// and the first small column. Stripe k starts at x = k Lx / n + offset.
DiscState stripes(int n_stripes, int columns, double gap, double offset = 0.3) {
  DiscState d;
  const double period = kLx / n_stripes;
  for (int k = 0; k < n_stripes; ++k) {
    const double x0 = k * period + offset;
    for (int c = 0; c < columns; ++c)
      for (double y = 0.6; y <= kLy - 0.5 + 1e-9; y += 1.05)
        add_disc(d, 0, 1.0, std::fmod(x0 + 1.05 * c, kLx), y, 0, 0);
    const double xs0 = x0 + 1.05 * (columns - 1) + gap;
    const double xs1 = (k + 1) * period + offset - gap;  // next stripe's first column minus gap
    for (double x = xs0; x <= xs1 + 1e-9; x += 0.75)
      for (double y = 0.45; y <= kLy - 0.35 + 1e-9; y += 0.75)
        add_disc(d, 1, 0.7, std::fmod(x, kLx), y, 0, 0);
  }
  return d;
}

// The neighbour fraction of the docs by brute force, for the real labels.
double like_brute(const DiscState& d, double Lx, double factor) {
  double sum = 0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.species[i] != 0) continue;
    std::size_t nb = 0, big = 0;
    for (std::size_t j = 0; j < d.size(); ++j) {
      if (j == i) continue;
      double dx = std::fabs(d.x[i] - d.x[j]);
      dx = std::min(dx, Lx - dx);
      const double dy = d.y[i] - d.y[j];
      const double cut = factor * 0.5 * (d.diameter[i] + d.diameter[j]);
      if (dx * dx + dy * dy < cut * cut) {
        ++nb;
        big += d.species[j] == 0;
      }
    }
    if (nb) { sum += double(big) / double(nb); ++c; }
  }
  return sum / double(c);
}

TEST(Analysis, MinimumImage) {
  EXPECT_NEAR(minimum_image(39.8, 40), -0.2, 1e-12);
  EXPECT_NEAR(minimum_image(-39.8, 40), 0.2, 1e-12);
  EXPECT_EQ(minimum_image(0.3, 40), 0.3);
  EXPECT_NEAR(minimum_image(80.5, 40), 0.5, 1e-12);
  EXPECT_LE(std::fabs(minimum_image(20.0, 40)), 20.0);
}

TEST(Analysis, ThreeStripesGiveMStarThreeAndOrderNearOne) {
  const DiscState d = stripes(3, 6, 0.95);
  const StructureFactor f = big_structure_factor(d, kLx, kLy);
  ASSERT_EQ(f.count, std::size_t(3 * 6 * 19));
  EXPECT_EQ(f.Sx.size(), 20u);  // floor(Lx / (2 D_b))
  EXPECT_EQ(f.Sy.size(), 20u);  // floor(Ly / D_b)
  EXPECT_EQ(f.m_star, 3);
  EXPECT_NEAR(f.wavelength, kLx / 3, 1e-12);
  // Big stripes 6.3 cm wide in a period of 13.3 cm: |<exp(-ikx)>| = sinc(pi
  // 0.47) = 0.67, S_x(3) ~ 0.45 N_b = 154 (157 measured); along y the
  // lattice is uniform (S_y <= 2).
  EXPECT_GT(f.Sx_peak, 100.0);
  EXPECT_GT(f.Sx_peak, 20 * f.Sy_peak);
  for (int m = 1; m <= 20; ++m) {
    if (m % 3 != 0) {
      EXPECT_LT(f.Sx[std::size_t(m - 1)], 0.1 * f.Sx_peak) << "m = " << m;
    }
  }
  std::printf("stripes: Sx_peak %.4g, Sy_peak %.4g\n", f.Sx_peak, f.Sy_peak);

  const Segregation s = segregation_order(d, kLx, kLy);
  // Interior big discs see only big neighbours, those at the stripe edges
  // one small one in a few: like ~ 0.96; the shuffled baseline is the
  // degree-weighted big fraction (~0.35 here).
  EXPECT_EQ(s.big_counted, f.count);
  EXPECT_GT(s.like, 0.9);
  EXPECT_GT(s.like_shuffled, 0.2);
  EXPECT_LT(s.like_shuffled, 0.5);
  EXPECT_GT(s.order, 0.85);
  EXPECT_LT(s.order, 1.0);
  EXPECT_NEAR(s.like, like_brute(d, kLx, 1.2), 1e-12);
  std::printf("stripes: like %.4f, shuffled %.4f, order %.4f\n", s.like, s.like_shuffled, s.order);
}

TEST(Analysis, SeparatedSpeciesGiveOrderExactlyOne) {
  // A gap of 1.5 cm between big and small columns: beyond 1.2 x 0.85 cm, so
  // no big disc has a small neighbour.
  const DiscState d = stripes(3, 5, 1.5);
  const Segregation s = segregation_order(d, kLx, kLy);
  EXPECT_EQ(s.like, 1.0);
  EXPECT_EQ(s.order, 1.0);
  EXPECT_LT(s.like_shuffled, 0.6);
}

TEST(Analysis, ShuffledLabelsGiveOrderNearZero) {
  const DiscState base = stripes(3, 6, 0.95);
  std::mt19937_64 g(12345);
  std::vector<double> orders;
  for (int k = 0; k < 20; ++k) {
    DiscState d = base;
    std::shuffle(d.species.begin(), d.species.end(), g);  // labels only: diameters stay
    const Segregation s = segregation_order(d, kLx, kLy);
    orders.push_back(s.order);
    // The fluctuation of one labelling: about 1/sqrt(N_b x neighbours) /
    // (1 - baseline) ~ 0.02 estimated, 0.03 measured (sd of these 20); 0.1
    // is more than three of those.
    EXPECT_LT(std::fabs(s.order), 0.1) << "shuffle " << k;
  }
  double m = 0, v = 0;
  for (double o : orders) m += o;
  m /= double(orders.size());
  for (double o : orders) v += (o - m) * (o - m);
  const double se = std::sqrt(v / double(orders.size() - 1) / double(orders.size()));
  EXPECT_GT(se, 0.0);
  EXPECT_LT(std::fabs(m), 4 * se) << "mean " << m << ", standard error " << se;
  std::printf("shuffled labels: mean order %.4f, sd %.4f\n", m, se * std::sqrt(double(orders.size())));
}

TEST(Analysis, RandomMixedInitialStateIsNotSegregated) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState d = build_initial_state(s);
  const Segregation g = segregation_order(d, s.Lx, s.Ly);
  EXPECT_GT(g.big_counted, 200u);
  EXPECT_LT(std::fabs(g.order), 0.1);
  EXPECT_NEAR(g.like, like_brute(d, s.Lx, 1.2), 1e-12);
}

TEST(Analysis, ShufflesAreKeyedBySeed) {
  const DiscState d = stripes(3, 6, 0.95);
  SegregationOptions a, b;
  b.seed = 7;
  const Segregation s1 = segregation_order(d, kLx, kLy, a), s2 = segregation_order(d, kLx, kLy, a);
  const Segregation s3 = segregation_order(d, kLx, kLy, b);
  EXPECT_EQ(s1.like_shuffled, s2.like_shuffled);
  EXPECT_NE(s1.like_shuffled, s3.like_shuffled);
  EXPECT_EQ(s1.like, s3.like);
}

TEST(Analysis, NeighbourSearchMatchesBruteForceAcrossTheSeam) {
  // Random positions (overlaps allowed), many of them near x = 0 and x = Lx.
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(0, 1);
  DiscState d;
  for (int i = 0; i < 600; ++i) {
    const int sp = u(g) < 0.4 ? 0 : 1;
    const double D = sp == 0 ? 1.0 : 0.5 + 0.4 * u(g);
    double x = u(g) * kLx;
    if (i % 3 == 0) x = u(g) < 0.5 ? 1.5 * u(g) : kLx - 1.5 * u(g);
    add_disc(d, sp, D, x, 0.5 * D + u(g) * (kLy - D), 0, 0);
  }
  for (double f : {1.0, 1.2, 2.0})
    EXPECT_NEAR(segregation_order(d, kLx, kLy, {f, 2, 1}).like, like_brute(d, kLx, f), 1e-12)
        << "factor " << f;
  // A narrow tray (fewer than 3 cells across) takes the all-pairs path.
  DiscState n;
  for (int i = 0; i < 60; ++i) add_disc(n, i % 2, 1.0, u(g) * 3.0, 0.5 + u(g) * 19, 0, 0);
  EXPECT_NEAR(segregation_order(n, 3.0, kLy).like, like_brute(n, 3.0, 1.2), 1e-12);
}

TEST(Analysis, IdealGasGivesStructureFactorOne) {
  // N_b = 300 independent uniform positions (y in the band the centres can
  // reach); S_x is exponential (mean 1, sd 1) and S_y chi-square with one
  // degree of freedom (mean 1, sd sqrt 2): 20 states x 20 modes give
  // standard errors 0.05 and 0.07; the bounds are four of those.
  std::mt19937_64 g(99);
  std::uniform_real_distribution<double> u(0, 1);
  double sx = 0, sy = 0;
  std::size_t nx = 0, ny = 0;
  for (int k = 0; k < 20; ++k) {
    DiscState d;
    for (int i = 0; i < 300; ++i) add_disc(d, 0, 1.0, u(g) * kLx, 0.5 + u(g) * (kLy - 1.0), 0, 0);
    for (int i = 0; i < 50; ++i) add_disc(d, 1, 0.7, u(g) * kLx, 0.35 + u(g) * (kLy - 0.7), 0, 0);
    const StructureFactor f = big_structure_factor(d, kLx, kLy);
    ASSERT_EQ(f.count, 300u);
    for (double v : f.Sx) { sx += v; ++nx; }
    for (double v : f.Sy) { sy += v; ++ny; }
  }
  EXPECT_NEAR(sx / double(nx), 1.0, 0.2);
  EXPECT_NEAR(sy / double(ny), 1.0, 0.28);
}

TEST(Analysis, LayersShowInTheProfileAlongY) {
  // Big discs below y = 10, small above (the shear-instability start): the
  // orientation is along y, S_y(1) is large, S_x small.
  DiscState d;
  for (double x = 0.5; x < kLx; x += 1.05)
    for (double y = 0.6; y < 10; y += 1.05) add_disc(d, 0, 1.0, x, y, 0, 0);
  for (double x = 0.4; x < kLx; x += 0.75)
    for (double y = 10.5; y < kLy - 0.35; y += 0.75) add_disc(d, 1, 0.7, x, y, 0, 0);
  const StructureFactor f = big_structure_factor(d, kLx, kLy);
  EXPECT_EQ(f.my_star, 1);
  EXPECT_GT(f.Sy_peak, 100.0);
  EXPECT_GT(f.Sy_peak, 100 * f.Sx_peak);
}

TEST(Analysis, NoBigDiscs) {
  DiscState d;
  add_disc(d, 1, 0.7, 1, 1, 0, 0);
  add_disc(d, 1, 0.7, 1.5, 1, 0, 0);
  const StructureFactor f = big_structure_factor(d, kLx, kLy);
  EXPECT_EQ(f.count, 0u);
  EXPECT_EQ(f.m_star, 0);
  EXPECT_TRUE(std::isnan(segregation_order(d, kLx, kLy).order));
}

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

}  // namespace
}  // namespace trayseg::test
