// Shared by the render tests (test_render.cpp, test_video.cpp): the paper's
// drive, a random mixture (temporary paths: temp_path, tests/helpers.hpp).
#pragma once

#include "tests/helpers.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <random>
#include <string>

namespace trayseg::test {

inline const TrayDrive kDrive{1.2, 12.0};

// A random, non-overlapping mixture with random velocities.
inline DiscState random_mixture(double Lx, double Ly, std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nv(0, 8);
  DiscState s;
  for (std::size_t tries = 0; s.size() < n && tries < 100000; ++tries) {
    const int sp = u(g) < 0.3 ? 0 : 1;
    const double D = sp == 0 ? 1.0 : 0.7 * (0.85 + 0.3 * u(g));
    const double x = u(g) * Lx, y = 0.5 * D + u(g) * (Ly - D);
    bool free = true;
    for (std::size_t i = 0; i < s.size() && free; ++i) {
      double dx = std::abs(s.x[i] - x);
      dx = std::min(dx, Lx - dx);
      free = std::hypot(dx, s.y[i] - y) >= 0.5 * (D + s.diameter[i]);
    }
    if (free) add_disc(s, sp, D, x, y, nv(g), nv(g));
  }
  return s;
}

}  // namespace trayseg::test
