// The sweep's phase classes (phase_class, app/studies/sweep.hpp) from the
// measures of built states: stripes, a random mixture, stripe-like noise
// without segregation, layers.
#include "app/studies/sweep.hpp"
#include "tests/helpers.hpp"
#include "physics/analysis/analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace trayseg::test {
namespace {

constexpr double kLx = 40, kLy = 20;

// Big (D = 1, lattice 1.05 cm) and small (D = 0.7, lattice 0.75 cm) columns
// filling [x0, x1) with `big` or small discs.
void fill(DiscState& d, double x0, double x1, bool big) {
  const double s = big ? 1.05 : 0.75, D = big ? 1.0 : 0.7;
  for (double x = x0 + 0.5 * s; x < x1; x += s)
    for (double y = 0.5 * s + 0.05; y <= kLy - 0.5 * D; y += s) add_disc(d, big ? 0 : 1, D, x, y, 0, 0);
}

PhaseMeasures measures(const DiscState& d, double msd, bool sqrt3) {
  return {coarse_segregation(d, kLx, kLy).order, stripe_profile(d, kLx).count, msd, sqrt3};
}

TEST(SweepClasses, StripesMixturesGlassAndLayers) {
  const SweepOptions o;
  DiscState stripes;
  for (int k = 0; k < 4; ++k) {
    fill(stripes, 10 * k, 10 * k + 5, true);
    fill(stripes, 10 * k + 5, 10 * k + 10, false);
  }
  EXPECT_EQ(phase_class(measures(stripes, 1.0, false), o), "LS");
  EXPECT_EQ(phase_class(measures(stripes, 1.0, true), o), "CS");
  EXPECT_EQ(phase_class(measures(stripes, 0.01, true), o), "CS");  // arrested stripes stay stripes

  // The same positions, labels shuffled: a random mixture.
  DiscState mixed = stripes;
  std::mt19937_64 rng(5);
  std::shuffle(mixed.species.begin(), mixed.species.end(), rng);
  const PhaseMeasures m = measures(mixed, 1.0, false);
  EXPECT_LT(m.order_cg, o.order_cg_segregated);
  EXPECT_EQ(phase_class(m, o), "M");
  EXPECT_EQ(phase_class(measures(mixed, 0.01, false), o), "G");
  EXPECT_EQ(phase_class(measures(mixed, NAN, false), o), "M");  // no MSD: not a glass

  // Layers parallel to x: segregated but no band along x, so not striped
  // (as with the S_x rule before).
  DiscState layers;
  for (double x = 0.525; x < kLx; x += 1.05)
    for (double y = 0.55; y < 10; y += 1.05) add_disc(layers, 0, 1.0, x, y, 0, 0);
  for (double x = 0.375; x < kLx; x += 0.75)
    for (double y = 10.4; y < kLy - 0.35; y += 0.75) add_disc(layers, 1, 0.7, x, y, 0, 0);
  const PhaseMeasures l = measures(layers, 1.0, false);
  EXPECT_GE(l.order_cg, o.order_cg_segregated);
  EXPECT_EQ(l.stripe_count_rs, 0);
  EXPECT_EQ(phase_class(l, o), "M");
}

TEST(SweepClasses, TheThresholdsDecide) {
  const SweepOptions o;
  // Bands but order_cg below the threshold: mixed; at the threshold: striped.
  EXPECT_EQ(phase_class({o.order_cg_segregated - 1e-9, 3, 1.0, false}, o), "M");
  EXPECT_EQ(phase_class({o.order_cg_segregated, 3, 1.0, false}, o), "LS");
  EXPECT_EQ(phase_class({0.9, 0, 1.0, false}, o), "M");
  EXPECT_EQ(phase_class({NAN, 3, 1.0, false}, o), "M");  // undefined order_cg is not segregated
  EXPECT_EQ(phase_class({0.0, 0, o.msd_glass - 1e-9, false}, o), "G");
  EXPECT_EQ(phase_class({0.0, 0, o.msd_glass, false}, o), "M");
}

}  // namespace
}  // namespace trayseg::test
