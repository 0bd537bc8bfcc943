// Noise only (A = 0): every disc reaches M <dv_a^2> = Gamma / mu per
// component. Discs are made tiny (D = 0.01 cm on a 200 x 200 cm tray) so that
// they practically never meet; the statistics come from 2000 discs per
// species sampled at 10 times.
#include "helpers.hpp"

#include <gtest/gtest.h>

namespace trayseg::test {
namespace {

class NoiseTemperature : public ::testing::TestWithParam<NoiseDistribution> {};

TEST_P(NoiseTemperature, EquipartitionPerSpecies) {
  Model m = paper_model(4e-4, false, true);
  m.Lx = m.Ly = 200.0;
  m.noise_distribution = GetParam();
  m.seed = 12345;
  DiscState d;
  const int per_species = 2000;
  for (int k = 0; k < 2 * per_species; ++k) {
    add_disc(d, k % 2, 0.01, 2.0 + 4.0 * (k % 50), 2.0 + 4.0 * (k / 50) * 0.5, 0.0, 0.0);
  }
  auto b = make_reference_backend(m, d, BackendOptions{2, 0.5});
  const double tau_b = m.species[0].mass / m.species[0].drag;
  b->advance(std::uint64_t(6 * tau_b / m.dt));  // equilibrate: 6 tau of the slow species
  double sum[2] = {0, 0}, sum2[2] = {0, 0};
  int count[2] = {0, 0};
  DiscState s;
  for (int sample = 0; sample < 10; ++sample) {
    b->advance(std::uint64_t(0.5 * tau_b / m.dt));
    b->read_state(s);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int sp = s.species[i];
      for (double v : {s.vx[i], s.vy[i]}) {
        const double e = m.species[sp].mass * v * v;
        sum[sp] += e;
        sum2[sp] += e * e;
        ++count[sp];
      }
    }
  }
  for (int sp = 0; sp < 2; ++sp) {
    const double mean = sum[sp] / count[sp];
    // Error bar: samples 0.5 tau apart are correlated (v^2 decays as e^{-t/(tau/2)}:
    // 37% between neighbours); count them as a third as many, conservatively.
    const double var = sum2[sp] / count[sp] - mean * mean;
    const double err = std::sqrt(var / (count[sp] / 3.0));
    const double expect = m.Gamma / m.species[sp].drag;  // 0.714 (big), 0.588 (small) erg
    RecordProperty(sp == 0 ? "kT_big" : "kT_small", std::to_string(mean) + " +- " + std::to_string(err));
    EXPECT_LT(err, 0.01 * expect) << "the sample is too small for a 3% test";
    EXPECT_NEAR(mean, expect, 0.03 * expect) << "species " << sp << ": " << mean << " +- " << err;
  }
  EXPECT_NEAR(m.Gamma / m.species[0].drag, 0.714, 0.001);
  EXPECT_NEAR(m.Gamma / m.species[1].drag, 0.588, 0.001);
}

INSTANTIATE_TEST_SUITE_P(GaussianAndUniform, NoiseTemperature,
                         ::testing::Values(NoiseDistribution::Gaussian, NoiseDistribution::Uniform));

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
