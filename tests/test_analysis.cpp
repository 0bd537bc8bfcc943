// Analysis measures (physics/analysis/analysis.hpp) on states whose answer is known:
// hand-made stripes, shuffled labels, an ideal gas, layers; the neighbour
// search against brute force, across the periodic seam.
#include "physics/analysis/analysis.hpp"
#include "app/studies/analyze.hpp"
#include "app/io/dump.hpp"
#include "helpers.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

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

// ---------------------------------------------------------------------------
// g(r), psi_6, stripes, clusters, interface, MSD, potential.

// A triangular lattice of big discs (D = 1), spacing a, rows along x: Lx must
// hold a whole number of columns (Lx = a columns), rows from y = 0.6 while the
// centre stays below Ly - 0.5. jitter: Gaussian sd (cm) of each coordinate.
DiscState triangular(double a, int columns, double Ly, double jitter = 0, std::uint64_t seed = 1) {
  DiscState d;
  std::mt19937_64 g(seed);
  std::normal_distribution<double> n(0, 1);
  const double Lx = a * columns, dy = a * std::sqrt(3.0) / 2;
  int row = 0;
  for (double y = 0.6; y <= Ly - 0.5 + 1e-9; y += dy, ++row)
    for (int c = 0; c < columns; ++c) {
      double x = (c + 0.5 * (row % 2)) * a, yy = y;
      if (jitter > 0) {
        x += jitter * n(g);
        yy = std::min(Ly - 0.5, std::max(0.5, yy + jitter * n(g)));
      }
      x = std::fmod(x + Lx, Lx);
      add_disc(d, 0, 1.0, x, yy, 0, 0);
    }
  return d;
}

// n big discs (D = 1) uniform in the band their centres can reach.
DiscState ideal_gas(int n, double Lx, double Ly, std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(0, 1);
  DiscState d;
  for (int i = 0; i < n; ++i) add_disc(d, 0, 1.0, u(g) * Lx, 0.5 + u(g) * (Ly - 1.0), 0, 0);
  return d;
}

// Random sequential addition of hard big discs (D = 1) to area fraction phi
// (of Lx Ly): a disordered packing with a contact peak and no crystal order.
DiscState random_sequential_addition(double phi, double Lx, double Ly, std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(0, 1);
  const int n = int(std::lround(phi * Lx * Ly / (kPi / 4)));
  const int cx = int(Lx), cy = int(Ly);  // 1 cm cells: a disc meets only the 3 x 3 around it
  std::vector<std::vector<int>> cells(std::size_t(cx * cy));
  DiscState d;
  while (int(d.size()) < n) {
    const double x = u(g) * Lx, y = 0.5 + u(g) * (Ly - 1.0);
    const int ix = std::min(cx - 1, int(x / Lx * cx)), iy = std::min(cy - 1, int(y / Ly * cy));
    bool free = true;
    for (int oy = -1; oy <= 1 && free; ++oy)
      for (int ox = -1; ox <= 1 && free; ++ox) {
        const int yy = iy + oy, xx = (ix + ox + cx) % cx;
        if (yy < 0 || yy >= cy) continue;
        for (int j : cells[std::size_t(yy * cx + xx)]) {
          const double dx = minimum_image(x - d.x[std::size_t(j)], Lx), dy = y - d.y[std::size_t(j)];
          if (dx * dx + dy * dy < 1.0) { free = false; break; }
        }
      }
    if (!free) continue;
    cells[std::size_t(iy * cx + ix)].push_back(int(d.size()));
    add_disc(d, 0, 1.0, x, y, 0, 0);
  }
  return d;
}

TEST(PairCorrelation, PairCountsMatchBruteForceAcrossTheSeam) {
  std::mt19937_64 g(5);
  DiscState d = ideal_gas(400, kLx, kLy, g);
  for (int i = 0; i < 40; ++i) d.x[std::size_t(i)] = std::fmod(39.0 + 2.0 * i / 40.0, kLx);  // at the seam
  add_disc(d, 1, 0.7, 10, 10, 0, 0);  // a small disc does not count
  const PairCorrelation p = big_pair_correlation(d, kLx, kLy);
  ASSERT_EQ(p.count, 400u);
  std::vector<double> brute(p.pairs.size(), 0.0);
  for (std::size_t i = 0; i < 400; ++i)
    for (std::size_t j = 0; j < 400; ++j) {
      if (i == j) continue;
      const double dx = minimum_image(d.x[i] - d.x[j], kLx), dy = d.y[i] - d.y[j];
      const std::size_t k = std::size_t(std::sqrt(dx * dx + dy * dy) / p.bin_width);
      if (k < brute.size()) brute[k] += 1;
    }
  for (std::size_t k = 0; k < brute.size(); ++k) EXPECT_EQ(p.pairs[k], brute[k]) << "bin " << k;
  EXPECT_EQ(p.pairs.size(), 80u);  // r_max 4 D_b in bins of 0.05 D_b
  EXPECT_NEAR(p.r.back(), 3.975, 1e-12);
}

TEST(PairCorrelation, IdealGasGivesOneWithTheWallCorrection) {
  // A narrow tray (Ly = 6 cm) so that most annuli are clipped by the walls:
  // 200 big discs uniform in their band, 40 states summed. For an ideal gas
  // each bin's g has the Poisson error sqrt(2 / expected); every bin must be
  // within 4 of those, and chi^2 per bin within 4 sd (sqrt(2 / bins)) of 1.
  const double Ly = 6;
  std::mt19937_64 g(2024);
  PairCorrelation sum;
  for (int k = 0; k < 40; ++k) sum.add(big_pair_correlation(ideal_gas(200, kLx, Ly, g), kLx, Ly));
  ASSERT_EQ(sum.frames, 40u);
  const std::size_t nb = sum.g.size();
  double chi2 = 0, worst = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double sd = std::sqrt(2 / sum.expected[k]);
    const double z = (sum.g[k] - 1) / sd;
    chi2 += z * z;
    worst = std::max(worst, std::fabs(z));
    EXPECT_LT(std::fabs(z), 4.0) << "r = " << sum.r[k] << ", g = " << sum.g[k] << " +- " << sd;
  }
  chi2 /= double(nb);
  EXPECT_NEAR(chi2, 1.0, 4 * std::sqrt(2.0 / double(nb)));
  // The correction matters here: without it (whole annuli) g(3.5 D) would
  // read expected / whole-annulus count.
  const std::size_t k35 = 70;
  const double rho = 199.0 / (kLx * (Ly - 1)), r1 = k35 * sum.bin_width, r2 = r1 + sum.bin_width;
  const double whole = 40 * 200 * rho * kPi * (r2 * r2 - r1 * r1);
  EXPECT_LT(sum.expected[k35] / whole, 0.7);
  EXPECT_EQ(classify_structure(sum).phase, Structure::None);
  std::printf("measured: ideal gas (Ly 6, 40 x 200 discs): chi2/bin %.3f over %zu bins, worst |z| %.2f, "
              "clipped/whole annulus at 3.5 D %.3f, g(3.5 D) %.3f +- %.3f\n",
              chi2, nb, worst, sum.expected[k35] / whole, sum.g[k35], std::sqrt(2 / sum.expected[k35]));
}

TEST(PairCorrelation, AddRefusesAnotherBinning) {
  std::mt19937_64 g(1);
  const DiscState d = ideal_gas(50, kLx, kLy, g);
  PairCorrelation a = big_pair_correlation(d, kLx, kLy);
  PairCorrelationOptions o;
  o.bin_width = 0.1;
  EXPECT_THROW(a.add(big_pair_correlation(d, kLx, kLy, o)), std::invalid_argument);
  o.bin_width = 0;
  EXPECT_THROW(big_pair_correlation(d, kLx, kLy, o), std::invalid_argument);
}

TEST(PairCorrelation, PerfectTriangularLatticeHasPeaksAtDSqrt3D2D) {
  const double a = 1.01;
  const DiscState d = triangular(a, 40, kLy);
  const double Lx = 40 * a;
  const PairCorrelation p = big_pair_correlation(d, Lx, kLy);
  const StructureTest t = classify_structure(p);
  // Peaks at a, sqrt(3) a, 2 a (1.01, 1.749, 2.02) within a bin (0.05 D_b).
  auto has_peak = [&](double r) {
    for (const auto& pk : t.peaks)
      if (std::fabs(pk.r - r) < 0.05) return true;
    return false;
  };
  EXPECT_TRUE(has_peak(a));
  EXPECT_TRUE(has_peak(std::sqrt(3.0) * a));
  EXPECT_TRUE(has_peak(2 * a));
  EXPECT_FALSE(has_peak(1.5 * a));
  EXPECT_NEAR(t.first.r, a, 0.05);
  EXPECT_NEAR(t.sqrt3.r, std::sqrt(3.0) * a, 0.05);
  EXPECT_NEAR(t.second.r, 2 * a, 0.05);
  EXPECT_TRUE(t.has_sqrt3_peak);
  EXPECT_EQ(t.phase, Structure::Crystal);
  EXPECT_EQ(t.dip, 0.0);  // no pair between sqrt(3) a and 2 a
  const BondOrder b = big_bond_order(d, Lx, kLy);
  EXPECT_EQ(b.counted, d.size());
  EXPECT_NEAR(b.global, 1.0, 1e-12);
  EXPECT_NEAR(b.local, 1.0, 1e-12);
  EXPECT_GT(b.mean_neighbours, 5.5);  // 6 inside, 4 in the rows at the walls
  EXPECT_LT(b.mean_neighbours, 6.0);
  std::printf("measured: perfect lattice: peaks at %.3f (%.1f), %.3f (%.1f), %.3f (%.1f) D_b; psi6 %.15f / %.15f\n",
              t.first.r, t.first.height, t.sqrt3.r, t.sqrt3.height, t.second.r, t.second.height, b.global,
              b.local);
}

TEST(PairCorrelation, ThermalCrystalKeepsTheSqrt3Peak) {
  // Spacing 1.05 D with a jitter of 0.04 D per coordinate, one state.
  const DiscState d = triangular(1.05, 38, kLy, 0.04, 7);
  const double Lx = 38 * 1.05;
  const StructureTest t = classify_structure(big_pair_correlation(d, Lx, kLy));
  EXPECT_TRUE(t.has_sqrt3_peak);
  EXPECT_EQ(t.phase, Structure::Crystal);
  EXPECT_NEAR(t.sqrt3.r, std::sqrt(3.0) * 1.05, 0.06);
  const BondOrder b = big_bond_order(d, Lx, kLy);
  EXPECT_GT(b.local, 0.8);
  EXPECT_GT(b.global, 0.8);
  std::printf("measured: jittered lattice: sqrt3 peak %.3f at %.3f D_b, dip %.3f, prominence %.3f; psi6 %.3f / %.3f\n",
              t.sqrt3.height, t.sqrt3.r, t.dip, t.sqrt3_prominence, b.global, b.local);
}

TEST(PairCorrelation, DisorderedPackingIsLiquidWithoutSqrt3Peak) {
  // Random sequential addition to Phi_b = 0.45, 10 states summed.
  std::mt19937_64 g(11);
  PairCorrelation sum;
  BondOrder b;
  for (int k = 0; k < 10; ++k) {
    const DiscState d = random_sequential_addition(0.45, kLx, kLy, g);
    sum.add(big_pair_correlation(d, kLx, kLy));
    if (k == 0) b = big_bond_order(d, kLx, kLy);
  }
  const StructureTest t = classify_structure(sum);
  EXPECT_EQ(t.phase, Structure::Liquid);
  EXPECT_FALSE(t.has_sqrt3_peak);
  EXPECT_NEAR(t.first.r, 1.0, 0.05);
  EXPECT_GT(t.first.height, 2.0);
  EXPECT_LT(b.global, 5 / std::sqrt(double(b.counted)));  // no common orientation
  // Local order well below a crystal's (a disc with one neighbour has
  // |psi6| = 1, so a sparse disordered state does not reach 0).
  const BondOrder crystal = big_bond_order(triangular(1.05, 38, kLy, 0.04, 7), 38 * 1.05, kLy);
  EXPECT_LT(b.local, crystal.local - 0.2);
  std::printf("measured: RSA 0.45: first peak %.3f at %.3f D_b, sqrt3 prominence %.3f, psi6 %.3f / %.3f "
              "(%.2f neighbours; jittered crystal local %.3f)\n",
              t.first.height, t.first.r, t.sqrt3_prominence, b.global, b.local, b.mean_neighbours, crystal.local);
}

TEST(BondOrder, IdealGasHasNoGlobalOrder) {
  std::mt19937_64 g(8);
  const DiscState d = ideal_gas(300, kLx, kLy, g);
  const BondOrder b = big_bond_order(d, kLx, kLy);
  ASSERT_GT(b.counted, 100u);
  EXPECT_LT(b.global, 4 / std::sqrt(double(b.counted)));  // |mean of n unit phases| ~ 1/sqrt(n)
  DiscState none;
  add_disc(none, 0, 1, 5, 5, 0, 0);
  EXPECT_TRUE(std::isnan(big_bond_order(none, kLx, kLy).global));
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

// Clusters -------------------------------------------------------------------

// n touching big discs (D = 1) in a line from (x0, y0) at angle `deg` to x.
void line_of_discs(DiscState& d, int n, double x0, double y0, double deg, double Lx) {
  const double c = std::cos(deg * kPi / 180), s = std::sin(deg * kPi / 180);
  for (int i = 0; i < n; ++i) add_disc(d, 0, 1.0, std::fmod(x0 + i * c + 10 * Lx, Lx), y0 + i * s, 0, 0);
}

TEST(Clusters, StraightLineIsElongatedAlongItsDirection) {
  // 12 discs: G = diag((n^2 - 1)/12 + 1/16, 1/16) along the line, so
  // elongation = sqrt(1 + 4 (n^2 - 1) / 3) = 13.84.
  const double expect = std::sqrt(1 + 4.0 * (144 - 1) / 3.0);
  for (double deg : {0.0, 30.0, 90.0, -45.0}) {
    DiscState d;
    line_of_discs(d, 12, 34.0, deg < 0 ? 15.0 : 2.0, deg, kLx);  // the 0-degree line crosses the seam
    add_disc(d, 1, 0.7, d.x[3], d.y[3] + 0.85, 0, 0);  // a small disc touching it: other species
    line_of_discs(d, 5, 10.0, 18.0, 0.0, kLx);          // a short line: below min_size
    const ClusterStats c = like_species_clusters(d, kLx, kLy);
    ASSERT_EQ(c.clusters.size(), 1u) << deg;
    const ClusterShape& s = c.clusters[0];
    EXPECT_EQ(s.size, 12u);
    EXPECT_FALSE(s.wraps);
    EXPECT_NEAR(s.elongation, expect, 1e-9) << deg;
    EXPECT_NEAR(s.angle, deg, 1e-9);
    EXPECT_NEAR(c.cos2theta, std::cos(2 * deg * kPi / 180), 1e-9);
    EXPECT_EQ(c.discs_in_kept, 12u);
    if (deg == 0.0) {
      EXPECT_NEAR(s.cx, std::fmod(34.0 + 5.5, kLx), 1e-9);
      EXPECT_NEAR(c.anisotropy_x, expect * expect, 1e-6);
    }
  }
}

TEST(Clusters, RoundBlobIsIsotropicAndABandWraps) {
  DiscState d;
  // Discs of a triangular lattice within 4 cm of (20, 10).
  const DiscState lat = triangular(1.0, 40, kLy);
  for (std::size_t i = 0; i < lat.size(); ++i)
    if (std::hypot(lat.x[i] - 20, lat.y[i] - 10) < 4) add_disc(d, 0, 1, lat.x[i], lat.y[i], 0, 0);
  const std::size_t blob = d.size();
  line_of_discs(d, 40, 0.5, 2.0, 0.0, kLx);  // a closed band around the tray
  const ClusterStats c = like_species_clusters(d, kLx, kLy);
  ASSERT_EQ(c.clusters.size(), 2u);
  ASSERT_GT(blob, 40u);  // largest first
  EXPECT_EQ(c.clusters[0].size, blob);
  EXPECT_FALSE(c.clusters[0].wraps);
  EXPECT_LT(c.clusters[0].elongation, 1.1);
  EXPECT_EQ(c.clusters[1].size, 40u);
  EXPECT_TRUE(c.clusters[1].wraps);
  EXPECT_EQ(c.wrapping, 1u);
  EXPECT_EQ(c.shaped, 1u);
  EXPECT_NEAR(c.mean_elongation, c.clusters[0].elongation, 1e-12);
  std::printf("measured: round blob of %zu discs: elongation %.4f\n", blob, c.clusters[0].elongation);
}

// Interface ------------------------------------------------------------------

// n discs (D = 1) uniform on 320 x 20, big below h(x) = 10 + a sin(2 pi m x / Lx + phase).
DiscState sine_layers(double a, int m, double phase, int n, std::mt19937_64& g) {
  const double Lx = 320;
  std::uniform_real_distribution<double> u(0, 1);
  DiscState d;
  for (int i = 0; i < n; ++i) {
    const double x = u(g) * Lx, y = 0.5 + u(g) * (kLy - 1);
    const double h = 10 + a * std::sin(2 * kPi * m * x / Lx + phase);
    add_disc(d, y < h ? 0 : 1, 1.0, x, y, 0, 0);
  }
  return d;
}

TEST(Interface, SineInterfaceGivesItsAmplitude) {
  const double Lx = 320, a = 1.5;
  const int m = 4;
  std::mt19937_64 g(77);
  const DiscState d = sine_layers(a, m, 0.7, 8000, g);  // 25 discs per 1 cm bin
  const Interface f = layer_interface(d, Lx, kLy);
  ASSERT_EQ(f.x.size(), 320u);
  EXPECT_EQ(f.amplitude.size(), 80u);
  EXPECT_EQ(f.invalid, 0u);
  EXPECT_TRUE(f.big_below);
  // The bin error: residuals against the bin mean of the true h. |h_m| then
  // has the error sd sqrt(2 / n_bins) (a Fourier sum of the residuals).
  double r2 = 0;
  for (std::size_t b = 0; b < f.x.size(); ++b) {
    const double x0 = f.x[b] - 0.5, x1 = f.x[b] + 0.5, k = 2 * kPi * m / Lx;
    const double hmean = 10 + a * (std::cos(k * x0 + 0.7) - std::cos(k * x1 + 0.7)) / (k * (x1 - x0));
    r2 += (f.h[b] - hmean) * (f.h[b] - hmean);
  }
  const double sd_bin = std::sqrt(r2 / double(f.x.size()));
  const double sd_am = sd_bin * std::sqrt(2.0 / double(f.x.size()));
  EXPECT_EQ(f.m_strongest, m);
  EXPECT_NEAR(f.amplitude[std::size_t(m - 1)], a, 4 * sd_am);
  EXPECT_NEAR(f.mean, 10.0, 4 * sd_bin / std::sqrt(double(f.x.size())));
  EXPECT_NEAR(f.width, a / std::sqrt(2.0), 4 * sd_bin);
  EXPECT_LT(sd_am, 0.05 * a);  // the test resolves the amplitude to 5%
  for (int k = 1; k <= 80; ++k)
    if (k != m) {
      EXPECT_LT(f.amplitude[std::size_t(k - 1)], 5 * sd_am) << "mode " << k;
    }
  std::printf("measured: sine interface a = %.2f m = %d: |h_m| %.4f (sd %.4f), mean %.4f, bin sd %.3f cm\n", a,
              m, f.amplitude[std::size_t(m - 1)], sd_am, f.mean, sd_bin);
  // Big discs above: the same interface, big_below false.
  DiscState flip = d;
  for (auto& s : flip.species) s = std::uint8_t(1 - s);
  const Interface ff = layer_interface(flip, Lx, kLy);
  EXPECT_FALSE(ff.big_below);
  EXPECT_EQ(ff.h, f.h);
}

TEST(Interface, InvalidBinsAreInterpolatedAndNamed) {
  DiscState d;
  for (double x = 0.5; x < 40; x += 1.0) {
    if (x > 20 && x < 23) continue;  // 3 bins empty
    add_disc(d, 0, 1, x, 5, 0, 0);
    add_disc(d, 1, 1, x, 7, 0, 0);
  }
  const Interface f = layer_interface(d, kLx, kLy);
  EXPECT_EQ(f.invalid, 3u);
  EXPECT_TRUE(std::isnan(f.h[21]));
  EXPECT_EQ(f.h[0], 6.0);
  EXPECT_NEAR(f.mean, 6.0, 1e-12);
  for (double v : f.amplitude) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(Interface, GrowingModeGivesItsGrowthRate) {
  // h = 10 + 0.3 exp(0.1 t) sin(2 pi 6 x / Lx) sampled every 2 s to 20 s,
  // each state drawn afresh.
  const double sigma = 0.1, a0 = 0.3;
  const int m = 6;
  std::mt19937_64 g(4);
  std::vector<double> t;
  std::vector<std::vector<double>> spectra;
  for (int k = 0; k <= 10; ++k) {
    t.push_back(2.0 * k);
    spectra.push_back(layer_interface(sine_layers(a0 * std::exp(sigma * t.back()), m, 0.2, 8000, g), 320, kLy).amplitude);
  }
  const GrowthFit f = fastest_growing_mode(t, spectra, 0, 20);
  EXPECT_EQ(f.m, m);
  EXPECT_EQ(f.points, 11u);
  EXPECT_LT(f.rate_error, 0.1 * sigma);
  EXPECT_NEAR(f.rate, sigma, 4 * f.rate_error);
  // a(0): the noise of one |h_m| is sd_c = rms(other modes) / sqrt(2)
  // (Rayleigh), i.e. sd_c / a0 in ln a(0), times the intercept's leverage
  // sqrt(1/n + <t>^2 / sum (t - <t>)^2) = sqrt(1/11 + 100/440).
  double q = 0, nq = 0;
  for (const auto& sp : spectra)
    for (std::size_t k = 0; k < sp.size(); ++k)
      if (int(k) + 1 != m) { q += sp[k] * sp[k]; ++nq; }
  const double sd_c = std::sqrt(q / nq / 2);
  const double sd_ln_a0 = sd_c / a0 * std::sqrt(1.0 / 11 + 100.0 / 440);
  EXPECT_NEAR(std::log(f.amplitude_start / a0), 0.0, 4 * sd_ln_a0);
  std::printf("measured: growth: mode %d, rate %.4f +- %.4f 1/s (true %.2f), a(0) %.3f (true %.2f, sd %.3f)\n",
              f.m, f.rate, f.rate_error, sigma, f.amplitude_start, a0, a0 * sd_ln_a0);
  // A window restricts the fit.
  EXPECT_EQ(fastest_growing_mode(t, spectra, 5, 13).points, 4u);
}

TEST(Interface, ExactExponentialFit) {
  std::vector<double> t, a;
  for (int k = 0; k < 6; ++k) { t.push_back(0.5 * k); a.push_back(2.0 * std::exp(-0.3 * 0.5 * k)); }
  a.push_back(0);  // not positive: skipped
  t.push_back(10);
  const GrowthFit f = fit_growth_rate(t, a, 0, 100);
  EXPECT_EQ(f.points, 6u);
  EXPECT_NEAR(f.rate, -0.3, 1e-12);
  EXPECT_NEAR(f.rate_error, 0, 1e-9);
  EXPECT_NEAR(f.amplitude_start, 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(fit_growth_rate(t, a, 0, 0.1).rate));  // one point
}

// Mean force and potential ----------------------------------------------------

TEST(MeanForce, LinearForceIntegratesExactly) {
  // F = c (r0 - r): V(r) = c [(r0 rmax - rmax^2/2) - (r0 r - r^2/2)]; the
  // trapezoidal rule is exact for a linear F.
  const double c = 3.0, r0 = 0.4, rmax = 2.0;
  std::vector<double> r, F;
  for (double x = 0; x <= rmax + 1e-12; x += 0.05) { r.push_back(x); F.push_back(c * (r0 - x)); }
  r.back() = rmax;
  F.back() = c * (r0 - rmax);
  const auto V = potential_from_mean_force(r, F);
  for (std::size_t k = 0; k < r.size(); ++k)
    EXPECT_NEAR(V[k], c * ((r0 * rmax - rmax * rmax / 2) - (r0 * r[k] - r[k] * r[k] / 2)), 1e-12);
  EXPECT_EQ(V.back(), 0.0);
}

TEST(MeanForce, ExponentialForceWithinTheTrapezoidBound) {
  // F = A exp(-r / l): V = A l (exp(-r/l) - exp(-rmax/l)); error bound
  // (rmax - r) h^2 max|F''| / 12.
  const double A = 2.0, l = 0.3, h = 0.02, rmax = 3.0;
  std::vector<double> r, F;
  for (int k = 0; k <= int(std::lround(rmax / h)); ++k) { r.push_back(k * h); F.push_back(A * std::exp(-k * h / l)); }
  const auto V = potential_from_mean_force(r, F);
  double worst = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double exact = A * l * (std::exp(-r[k] / l) - std::exp(-rmax / l));
    const double bound = (rmax - r[k]) * h * h * A / (l * l) * std::exp(-r[k] / l) / 12;
    EXPECT_LE(std::fabs(V[k] - exact), bound + 1e-15) << r[k];
    worst = std::max(worst, std::fabs(V[k] - exact));
  }
  EXPECT_GT(worst, 0.0);
  EXPECT_NEAR(V[0], A * l, 1e-3);
  std::printf("measured: exponential force: V(0) %.6f (exact %.6f), largest error %.2e\n", V[0],
              A * l * (1 - std::exp(-rmax / l)), worst);
  EXPECT_THROW(potential_from_mean_force({0, 1, 1}, {1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(potential_from_mean_force({0, 1}, {1}), std::invalid_argument);
}

TEST(MeanForce, LineOfCentresAcrossTheSeam) {
  // Disc 1 at x = 39.5, disc 2 at x = 0.7 (1.2 cm apart through the seam):
  // pushed apart by 5 dyn each.
  EXPECT_NEAR(line_of_centres_force(39.5, 10, 0.7, 10, -5, 0, 5, 0, kLx), 5.0, 1e-12);
  EXPECT_NEAR(line_of_centres_force(39.5, 10, 0.7, 10, 5, 0, -5, 0, kLx), -5.0, 1e-12);
  // A force perpendicular to the line of centres does not count.
  EXPECT_NEAR(line_of_centres_force(10, 10, 10, 11.2, 3, 0, 3, 0, kLx), 0.0, 1e-12);
  EXPECT_THROW(line_of_centres_force(1, 1, 1, 1, 0, 0, 0, 0, kLx), std::invalid_argument);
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

// trayseg analyze -------------------------------------------------------------

namespace fs = std::filesystem;

// A path in the temporary folder, unique to this process (test runs of
// other build folders may share the machine).
fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
}

int analyze_cli(const std::string& args) {
  const int rc = std::system((std::string(TRAYSEG_BINARY) + " " + args + " 2>/dev/null").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// analysis.csv as header + rows of cells.
std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::string& name) {
  const auto it = std::find(kAnalysisColumns.begin(), kAnalysisColumns.end(), name);
  EXPECT_NE(it, kAnalysisColumns.end()) << name;
  return std::size_t(it - kAnalysisColumns.begin());
}

TEST(AnalyzeCli, RunFolderAndDumpFileGiveEveryColumn) {
  const fs::path run = temp_path("trayseg_analyze_run");
  fs::remove_all(run);
  // 0.25 s of the stripes scene, a frame every drive period (1/12 s).
  ASSERT_EQ(analyze_cli("run " + std::string(TRAYSEG_SOURCE_DIR) +
                        "/scenarios/stripes.toml --set run.duration=0.25 --set run.dt=4e-5 "
                        "--set run.dump_interval=0.0833333333333 --no-video --no-progress --out " +
                        run.string()),
            0);
  const std::size_t frames = read_dump((run / "dump.lammpstrj").string()).size();
  ASSERT_GE(frames, 4u);
  ASSERT_EQ(analyze_cli("analyze " + run.string()), 0);
  const auto rows = read_csv(run / "analysis.csv");
  ASSERT_EQ(rows.size(), frames + 1);
  ASSERT_EQ(rows[0], kAnalysisColumns);
  for (std::size_t k = 1; k < rows.size(); ++k) ASSERT_EQ(rows[k].size(), kAnalysisColumns.size()) << "row " << k;
  auto num = [&](std::size_t row, const char* name) {
    const std::string& c = rows[row][column(name)];
    return c.empty() ? std::nan("") : std::stod(c);
  };
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(num(k, "n_big"), 306.0);
    EXPECT_EQ(num(k, "n_small"), 687.0);
    EXPECT_EQ(num(k, "stroboscopic"), 1.0) << "row " << k;  // every frame is one period apart
    if (k > 1) {
      EXPECT_GT(num(k, "kT_big"), 0.0) << "row " << k;  // masses from scenario.toml (the start is at rest)
    }
    EXPECT_TRUE(std::isfinite(num(k, "kT_small"))) << "row " << k;
    EXPECT_EQ(rows[k][column("structure")], "liquid");
    EXPECT_EQ(rows[k][column("orientation")], "none");
    EXPECT_LT(std::fabs(num(k, "order")), 0.5);
    EXPECT_NEAR(num(k, "g_peak1_r"), 1.0, 0.05);
    if (k > 1) {
      EXPECT_GT(num(k, "t"), num(k - 1, "t"));
    }
  }
  EXPECT_EQ(num(1, "msd"), 0.0);
  EXPECT_GT(num(rows.size() - 1, "msd"), 0.0);
  std::ifstream jf(run / "analysis.json");
  const nlohmann::json j = nlohmann::json::parse(jf);
  EXPECT_EQ(j["frames"].get<std::size_t>(), frames);
  EXPECT_EQ(j["msd"]["frames_used"].get<std::size_t>(), frames);
  EXPECT_EQ(j["g_r"]["r_over_D"].size(), 80u);
  EXPECT_EQ(j["g_r"]["average_frames"].get<std::size_t>(), frames - frames / 2);
  EXPECT_EQ(j["g_r"]["classification"]["phase"], "liquid");
  EXPECT_EQ(j["final"]["n_big"].get<double>(), 306.0);
  EXPECT_EQ(read_csv(run / "g_r.csv").size(), 81u);
  {  // one spectrum row per frame: t and |h_m| for m = 1..n_bins / 4 (40 bins of 1 cm: 10 modes)
    const auto spec = read_csv(run / "interface_spectrum.csv");
    ASSERT_EQ(spec.size(), frames + 1);
    ASSERT_EQ(spec[0].size(), 11u);
    EXPECT_EQ(spec[0][0], "t");
    EXPECT_EQ(spec[0][1], "h1");
    EXPECT_EQ(spec.back()[0], rows.back()[column("t")]);
  }
  std::printf("measured: analyze of 0.25 s of stripes: final order %s, m* %s, psi6 local %s, msd %s cm^2, kT_big %s erg\n",
              rows.back()[column("order")].c_str(), rows.back()[column("m_star")].c_str(),
              rows.back()[column("psi6_local")].c_str(), rows.back()[column("msd")].c_str(),
              rows.back()[column("kT_big")].c_str());

  // The dump file alone: no scenario, so no masses (kT empty) and no drive
  // (every frame in the MSD); --out FILE.csv puts the others beside it.
  const fs::path other = temp_path("trayseg_analyze_other");
  fs::remove_all(other);
  ASSERT_EQ(analyze_cli("analyze " + (run / "dump.lammpstrj").string() + " --out " + (other / "a.csv").string()), 0);
  const auto r2 = read_csv(other / "a.csv");
  ASSERT_EQ(r2.size(), frames + 1);
  EXPECT_EQ(r2.back()[column("kT_big")], "");
  EXPECT_EQ(r2.back()[column("order")], rows.back()[column("order")]);
  EXPECT_TRUE(fs::is_regular_file(other / "a.json"));
  EXPECT_TRUE(fs::is_regular_file(other / "a_g_r.csv"));
  EXPECT_TRUE(fs::is_regular_file(other / "a_interface_spectrum.csv"));
  fs::remove_all(other);
  fs::remove_all(run);
}

TEST(AnalyzeCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = temp_path("trayseg_analyze_bad");
  fs::remove_all(dir);
  fs::create_directories(dir / "empty");
  {
    std::ofstream(dir / "bad.lammpstrj") << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nnonsense\n";
  }
  const fs::path out = dir / "out";
  EXPECT_EQ(analyze_cli("analyze " + (dir / "missing").string() + " --out " + out.string()), 2);
  EXPECT_EQ(analyze_cli("analyze " + (dir / "empty").string() + " --out " + out.string()), 2);
  EXPECT_EQ(analyze_cli("analyze " + (dir / "bad.lammpstrj").string() + " --out " + out.string()), 2);
  EXPECT_EQ(analyze_cli("analyze " + (dir / "bad.lammpstrj").string() + " --gr-bin -1 --out " + out.string()), 2);
  EXPECT_EQ(analyze_cli("analyze"), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(dir / "empty"));
  // The library call names the file at fault.
  AnalyzeOptions o;
  o.input = (dir / "bad.lammpstrj").string();
  try {
    analyze(o);
    ADD_FAILURE() << "no error";
  } catch (const AnalyzeError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.lammpstrj"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A scenario file given instead of a run folder: exit 2, nothing written, and
// the message (its subject) says to run it first, with the command.
TEST(AnalyzeCli, ScenarioFileIsRefusedWithTheRunCommand) {
  const fs::path out = temp_path("trayseg_analyze_scenario_out");
  fs::remove_all(out);
  const std::string scen = std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml";
  EXPECT_EQ(analyze_cli("analyze " + scen + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  // Also without the .toml name: the text reads as TOML.
  const fs::path copy = temp_path("trayseg_analyze_scenario.cfg");
  fs::copy_file(scen, copy, fs::copy_options::overwrite_existing);
  for (const std::string& input : {scen, copy.string()}) {
    AnalyzeOptions o;
    o.input = input;
    o.out = out.string();
    try {
      analyze(o);
      ADD_FAILURE() << "no error for " << input;
    } catch (const AnalyzeError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("scenario file"), std::string::npos) << m;
      EXPECT_NE(m.find("trayseg run " + input), std::string::npos) << m;
    }
  }
  EXPECT_FALSE(fs::exists(out));
  fs::remove(copy);
}

TEST(AnalyzeCli, HandMadeStripesDumpGivesThreeStripes) {
  // A dump of the three-stripe state (two frames, 1 s apart), without a
  // scenario: m* = 3, wavelength 13.33 cm, perpendicular, order ~0.94.
  const fs::path dir = temp_path("trayseg_analyze_stripes");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const DiscState d = stripes(3, 6, 0.95);
  {
    std::ofstream f(dir / "dump.lammpstrj");
    write_dump_frame(f, 0.0, 0, kLx, kLy, d);
    write_dump_frame(f, 1.0, 1000, kLx, kLy, d);
  }
  AnalyzeOptions o;
  o.input = dir.string();
  const AnalyzeResult r = analyze(o);
  EXPECT_EQ(r.frames, 2u);
  const auto rows = read_csv(r.csv);
  ASSERT_EQ(rows.size(), 3u);
  const auto& last = rows[2];
  EXPECT_EQ(last[column("m_star")], "3");
  EXPECT_NEAR(std::stod(last[column("wavelength")]), kLx / 3, 1e-6);
  EXPECT_EQ(last[column("orientation")], "perpendicular");
  EXPECT_NEAR(std::stod(last[column("order")]), segregation_order(d, kLx, kLy).order, 1e-8);
  EXPECT_EQ(std::stod(last[column("msd")]), 0.0);  // nothing moved
  EXPECT_EQ(last[column("kT_big")], "");          // no scenario: no masses
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trayseg::test
