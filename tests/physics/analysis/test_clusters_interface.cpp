// Like-species clusters and the layer interface
// (physics/analysis/clusters_interface.cpp): shapes of lines, blobs and a band
// around the tray; a sine interface, invalid bins, a growing mode and its rate.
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

}  // namespace
}  // namespace trayseg::test
