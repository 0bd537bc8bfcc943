// Shared builders for the tests: the paper's model with switches for the
// parts a test isolates, and small hand-made states.
#pragma once

#include "backend.hpp"
#include "observables.hpp"

#include <cmath>

namespace trayseg::test {

constexpr double kPi = 3.14159265358979323846;

// The paper's parameters (physics.md) with drive and noise as asked.
inline Model paper_model(double dt, bool drive, bool noise) {
  Model m;
  m.dt = dt;
  m.drive = drive ? TrayDrive{1.2, 12.0} : TrayDrive{0.0, 0.0};
  m.Gamma = noise ? 0.2 : 0.0;
  return m;
}

// No tray drag at all (tau -> infinity): isolated collisions and momentum tests.
inline Model frictionless(Model m) {
  for (auto& s : m.species) s.drag = 1e-300;
  return m;
}

inline void add_disc(DiscState& d, int species, double diameter, double x, double y, double vx,
                     double vy) {
  d.x.push_back(x); d.y.push_back(y); d.vx.push_back(vx); d.vy.push_back(vy);
  d.diameter.push_back(diameter);
  d.species.push_back(std::uint8_t(species));
  d.fixed.push_back(0);
}

inline double total_px(const DiscState& d, const Model& m) {
  double p = 0;
  for (std::size_t i = 0; i < d.size(); ++i) p += m.species[d.species[i]].mass * d.vx[i];
  return p;
}

}  // namespace trayseg::test
