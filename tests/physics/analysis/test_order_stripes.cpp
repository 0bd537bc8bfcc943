// The order measures (physics/analysis/order_stripes.cpp) on states whose
// answer is known: hand-made stripes, shuffled labels, an ideal gas, layers;
// the neighbour search against brute force, across the periodic seam; the
// stripe pattern and the live measures of a run's series. The other measures:
// test_pair_correlation.cpp, test_clusters_interface.cpp,
// test_displacement.cpp, test_mean_force.cpp.
#include "physics/analysis/analysis.hpp"
#include "tests/helpers.hpp"
#include "tests/physics/analysis/states.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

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

TEST(Analysis, MedianIsTheMiddleValueOrTheMeanOfTheTwo) {
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(median({})));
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

struct StripeCase {
  int m, columns;
};

class StripeCount : public ::testing::TestWithParam<StripeCase> {};

TEST_P(StripeCount, MStarIsTheNumberOfStripePairs) {
  const StripeCase c = GetParam();
  const DiscState d = stripes(c.m, c.columns, 0.95);
  const StructureFactor f = big_structure_factor(d, kLx, kLy);
  const StripePattern p = stripe_pattern(f, kLx);
  EXPECT_EQ(p.m_star, c.m);
  EXPECT_NEAR(p.wavelength, kLx / c.m, 1e-12);
  EXPECT_EQ(p.orientation, StripeOrientation::Perpendicular);
  EXPECT_STREQ(to_string(p.orientation), "perpendicular");
  std::printf("measured: %d stripes: m* %d, S_x peak %.1f, S_y peak %.2f, threshold %.1f\n", c.m, p.m_star,
              p.Sx_peak, p.Sy_peak, p.threshold);
}

INSTANTIATE_TEST_SUITE_P(Analysis, StripeCount,
                         ::testing::Values(StripeCase{1, 12}, StripeCase{2, 9}, StripeCase{3, 6},
                                           StripeCase{4, 4}, StripeCase{5, 3}),
                         [](const ::testing::TestParamInfo<StripeCase>& i) {
                           return "m" + std::to_string(i.param.m);
                         });

TEST(StripePattern, LayersAlongYAreParallel) {
  // Big discs in 0 < y < 5 and 10 < y < 15, small discs elsewhere.
  DiscState d;
  for (double x = 0.5; x < kLx; x += 1.05)
    for (double y = 0.6; y < kLy - 0.4; y += 1.05) {
      const bool big = y < 5 || (y > 10 && y < 15);
      add_disc(d, big ? 0 : 1, big ? 1.0 : 0.7, x, y, 0, 0);
    }
  const StripePattern p = stripe_pattern(big_structure_factor(d, kLx, kLy), kLx);
  EXPECT_EQ(p.orientation, StripeOrientation::Parallel);
  EXPECT_GT(p.Sy_peak, 10 * p.Sx_peak);
  std::printf("measured: two big layers: S_y peak %.1f at mode %d, S_x peak %.3g\n", p.Sy_peak, p.my_star,
              p.Sx_peak);
}

TEST(StripePattern, MixedStatesHaveNoOrientation) {
  std::mt19937_64 g(31);
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    const StripePattern p = stripe_pattern(big_structure_factor(ideal_gas(306, kLx, kLy, g), kLx, kLy), kLx);
    EXPECT_EQ(p.orientation, StripeOrientation::None) << "state " << k;
    worst = std::max({worst, p.Sx_peak, p.Sy_peak});
  }
  // The packed mixed start of the stripes scene: walls layer the big discs
  // (a coherent S_y), still below the threshold.
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const StripePattern p = stripe_pattern(big_structure_factor(build_initial_state(s), s.Lx, s.Ly), s.Lx);
  EXPECT_EQ(p.orientation, StripeOrientation::None);
  std::printf("measured: ideal gas largest S peak %.2f of 20 states; stripes.toml start S_x %.2f S_y %.2f (threshold %.1f)\n",
              worst, p.Sx_peak, p.Sy_peak, p.threshold);
}

TEST(StripePattern, ShearSceneStartIsLayeredWithAFlatInterface) {
  // The layered start of scenarios/shear_instability.toml (320 x 20, big
  // discs below y = 10): parallel, the interface flat at about y = 10.
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/shear_instability.toml", {});
  const DiscState d = build_initial_state(s);
  const StripePattern p = stripe_pattern(big_structure_factor(d, s.Lx, s.Ly), s.Lx);
  EXPECT_EQ(p.orientation, StripeOrientation::Parallel);
  const Interface f = layer_interface(d, s.Lx, s.Ly);
  EXPECT_TRUE(f.big_below);
  EXPECT_EQ(f.invalid, 0u);
  EXPECT_NEAR(f.mean, 10.0, 1.0);
  EXPECT_LT(f.width, 1.0);
  EXPECT_LT(f.strongest_amplitude, 0.5);
  std::printf("measured: shear start: S_y peak %.0f (S_x %.1f), interface mean %.3f cm, width %.3f cm, "
              "strongest |h_m| %.3f cm at m = %d\n",
              p.Sy_peak, p.Sx_peak, f.mean, f.width, f.strongest_amplitude, f.m_strongest);
}

// live_measures ----------------------------------------------------------------

TEST(LiveMeasures, ColumnsAreTheMeasures) {
  const DiscState d = stripes(3, 6, 0.95);
  Model m;
  m.Lx = kLx;
  m.Ly = kLy;
  const auto v = live_measures(d, m);
  const std::vector<std::string> names = {"order", "m_star", "stripe_wavelength", "Sx_peak",
                                          "Sy_peak", "stripe_orientation", "psi6_global", "psi6_local",
                                          "stripe_count_rs", "big_band_mean", "order_cg"};
  ASSERT_EQ(v.size(), names.size());
  for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(v[k].first, names[k]);
  EXPECT_EQ(v[0].second, segregation_order(d, kLx, kLy).order);
  EXPECT_EQ(v[1].second, 3.0);
  EXPECT_NEAR(v[2].second, kLx / 3, 1e-12);
  EXPECT_EQ(v[5].second, 1.0);  // perpendicular
  const BondOrder b = big_bond_order(d, kLx, kLy);
  EXPECT_EQ(v[6].second, b.global);
  EXPECT_EQ(v[7].second, b.local);
}

}  // namespace
}  // namespace trayseg::test
