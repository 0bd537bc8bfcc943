// g(r) and the structure test (physics/analysis/pair_correlation.cpp) and the
// bond order psi_6: pair counts against brute force across the seam, an ideal
// gas with the wall correction, perfect and thermal triangular lattices, a
// disordered packing.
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

}  // namespace
}  // namespace trayseg::test
