// The mean force and its potential (physics/analysis/mean_force.cpp).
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

}  // namespace
}  // namespace trayseg::test
