// Hand-made states of the analysis tests (tests/physics/analysis/,
// tests/app/studies/test_analyze.cpp) whose measures are known.
#pragma once

#include "tests/helpers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace trayseg::test {

inline constexpr double kLx = 40, kLy = 20;

// n_stripes stripes of big discs (D = 1, square lattice of spacing 1.05 cm,
// `columns` columns each) perpendicular to x, small discs (D = 0.7, lattice
// 0.75 cm) in between, `gap` (cm) of centre distance between the last big
// and the first small column. Stripe k starts at x = k Lx / n + offset.
inline DiscState stripes(int n_stripes, int columns, double gap, double offset = 0.3) {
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

// A triangular lattice of big discs (D = 1), spacing a, rows along x: Lx must
// hold a whole number of columns (Lx = a columns), rows from y = 0.6 while the
// centre stays below Ly - 0.5. jitter: Gaussian sd (cm) of each coordinate.
inline DiscState triangular(double a, int columns, double Ly, double jitter = 0, std::uint64_t seed = 1) {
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
inline DiscState ideal_gas(int n, double Lx, double Ly, std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(0, 1);
  DiscState d;
  for (int i = 0; i < n; ++i) add_disc(d, 0, 1.0, u(g) * Lx, 0.5 + u(g) * (Ly - 1.0), 0, 0);
  return d;
}

}  // namespace trayseg::test
