// Noise only (A = 0): every disc reaches M <dv_a^2> = Gamma / mu per
// component. Discs are made tiny (D = 0.01 cm on a 200 x 200 cm tray) so that
// they practically never meet; the statistics come from 3000 discs per
// species sampled at 8 times, one relaxation time tau_b apart. The drag and
// noise update is exact at any dt, so a coarse dt tests the same law cheaply;
// 4e-4 s is just below the contact stability limit (a disc that drifts into
// a wall or another disc must still bounce).
#include "physics/reference/reference_backend.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <set>

#include <cstdio>

namespace trayseg::test {
namespace {

class NoiseTemperature : public ::testing::TestWithParam<std::tuple<NoiseDistribution, double>> {};

TEST_P(NoiseTemperature, EquipartitionPerSpecies) {
  const auto [dist, dt] = GetParam();
  Model m = paper_model(dt, false, true);
  m.Lx = m.Ly = 200.0;
  m.noise_distribution = dist;
  m.seed = 12345;
  DiscState d;
  const int per_species = 3000;
  for (int k = 0; k < 2 * per_species; ++k) {
    add_disc(d, k % 2, 0.01, 1.0 + 2.5 * (k % 78), 1.0 + 2.5 * (k / 78), 0.0, 0.0);
  }
  auto b = make_reference_backend(m, d, ReferenceOptions{1, 0.5});
  const double tau_b = m.species[0].mass / m.species[0].drag;
  b->advance(std::uint64_t(5 * tau_b / m.dt));  // equilibrate: 5 tau of the slow species
  EnergyMoments mo;
  DiscState s;
  for (int sample = 0; sample < 8; ++sample) {
    b->advance(std::uint64_t(tau_b / m.dt));
    b->read_state(s);
    mo.add(s, m);
  }
  for (int sp = 0; sp < 2; ++sp) {
    const double mean = mo.mean(sp);
    // Error bar: v^2 of one disc decorrelates as e^{-2t/tau}, so samples tau_b
    // apart are correlated by rho = e^-2 = 0.135 (big), less for small discs:
    // the variance of the mean grows by (1 + rho) / (1 - rho) = 1.31 at most.
    const double err = std::sqrt(1.31 * mo.variance(sp) / mo.count[sp]);
    const double expect = m.Gamma / m.species[sp].drag;  // 0.714 (big), 0.588 (small) erg
    RecordProperty(sp == 0 ? "kT_big" : "kT_small", std::to_string(mean) + " +- " + std::to_string(err));
    std::printf("measured: species %d: M<v^2> = %.4f +- %.4f erg (Gamma/mu = %.4f, %+.2f%%)\n", sp, mean,
                err, expect, 100 * (mean / expect - 1));
    EXPECT_LT(err, 0.01 * expect) << "the sample is too small for a 3% test";
    EXPECT_NEAR(mean, expect, 0.03 * expect) << "species " << sp << ": " << mean << " +- " << err;
  }
  EXPECT_NEAR(m.Gamma / m.species[0].drag, 0.714, 0.001);
  EXPECT_NEAR(m.Gamma / m.species[1].drag, 0.588, 0.001);
}

INSTANTIATE_TEST_SUITE_P(GaussianAndUniform, NoiseTemperature,
                         ::testing::Values(std::tuple{NoiseDistribution::Gaussian, 4e-4},
                                           std::tuple{NoiseDistribution::Uniform, 4e-4}),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) == NoiseDistribution::Gaussian
                                                  ? "gaussian" : "uniform") +
                                  "_dt" + std::to_string(int(std::get<1>(info.param) * 1e6)) + "us";
                         });

// The noise is a function of (seed, step, disc, stream) only.
TEST(CounterRng, PureFunctionOfKey) {
  const CounterRng a(7), b(7), c(8);
  const Pair2 x = a.pair(1000, 3, NoiseStream::TrayNoise, NoiseDistribution::Gaussian);
  const Pair2 y = b.pair(1000, 3, NoiseStream::TrayNoise, NoiseDistribution::Gaussian);
  const Pair2 z = c.pair(1000, 3, NoiseStream::TrayNoise, NoiseDistribution::Gaussian);
  const Pair2 w = a.pair(1000, 4, NoiseStream::TrayNoise, NoiseDistribution::Gaussian);
  EXPECT_EQ(x.x, y.x);
  EXPECT_EQ(x.y, y.y);
  EXPECT_NE(x.x, z.x);
  EXPECT_NE(x.x, w.x);
}

// Sub-run seeds (derived_seed): distinct over a block of seeds and indices,
// with no diagonal coincidences (sub-run k of seed s is not sub-run k - 1 of
// seed s + 1, as seed + index would give), and their streams uncorrelated.
TEST(DerivedSeed, DistinctAndUnrelatedStreams) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t s = 0; s < 64; ++s)
    for (std::uint64_t k = 0; k < 64; ++k) seen.insert(derived_seed(s, k));
  EXPECT_EQ(seen.size(), 64u * 64u);
  EXPECT_NE(derived_seed(1, 5), derived_seed(2, 4));
  EXPECT_NE(derived_seed(1, 5), derived_seed(5, 1));
  // Neighbouring sub-runs: the correlation of 20000 Gaussian draws is noise.
  const CounterRng a(derived_seed(1, 0)), b(derived_seed(1, 1));
  double sab = 0, saa = 0, sbb = 0;
  for (std::uint64_t n = 0; n < 20000; ++n) {
    const double x = a.pair(n, 0, NoiseStream::TrayNoise, NoiseDistribution::Gaussian).x;
    const double y = b.pair(n, 0, NoiseStream::TrayNoise, NoiseDistribution::Gaussian).x;
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 4 / std::sqrt(20000.0));  // 4 standard errors
}

// With Gamma = 0 the bath draws nothing and the noise never acts.
TEST(TrayBath, NoNoiseWithoutGamma) {
  const Model m = paper_model(1e-4, false, false);
  const TrayBath bath = m.bath();
  EXPECT_FALSE(bath.noise_on());
  double vx = 1.0, vy = 2.0;
  bath.apply(bath.coefficients(0), 1, 0, 0, vx, vy);
  const double a = std::exp(-1e-4 * m.species[1].drag / m.species[1].mass);
  EXPECT_DOUBLE_EQ(vx, a);
  EXPECT_DOUBLE_EQ(vy, 2 * a);
}

}  // namespace
}  // namespace trayseg::test
