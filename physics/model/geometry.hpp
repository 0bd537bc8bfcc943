// The periodic x axis: differences of positions taken to their nearest image.
#pragma once

#include <cmath>

namespace trayseg {

// Any dx taken to its periodic image closest to 0: the result is in
// [-Lx/2, Lx/2] (analysis, displacements over many periods).
inline double minimum_image(double dx, double Lx) { return dx - Lx * std::nearbyint(dx / Lx); }

// The same for a difference of two positions in [0, Lx) (|dx| < Lx): one
// comparison and at most one subtraction, for the force and list loops.
inline double minimum_image_wrapped(double dx, double Lx) {
  const double half = 0.5 * Lx;
  if (dx > half) return dx - Lx;
  if (dx < -half) return dx + Lx;
  return dx;
}

}  // namespace trayseg
