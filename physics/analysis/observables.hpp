// Per-species kinetic measures of a state.
#pragma once

#include "physics/backend.hpp"

#include <array>

namespace trayseg {

struct SpeciesKinetics {
  std::size_t count = 0;       // moving discs of the species
  double kinetic_energy = 0;   // sum 1/2 M v^2 (erg)
  double kT = 0;               // M <|v - <v>|^2> / 2, per degree of freedom (erg)
  double mean_vx = 0, mean_vy = 0;  // species mean velocity (cm/s)
};

inline std::array<SpeciesKinetics, kSpeciesCount> species_kinetics(const DiscState& d,
                                                                   const Model& m) {
  std::array<SpeciesKinetics, kSpeciesCount> k{};
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.fixed[i]) continue;
    auto& s = k[d.species[i]];
    ++s.count;
    s.mean_vx += d.vx[i];
    s.mean_vy += d.vy[i];
  }
  for (auto& s : k)
    if (s.count) { s.mean_vx /= double(s.count); s.mean_vy /= double(s.count); }
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.fixed[i]) continue;
    const int sp = d.species[i];
    auto& s = k[sp];
    const double M = m.species[sp].mass;
    s.kinetic_energy += 0.5 * M * (d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i]);
    const double ux = d.vx[i] - s.mean_vx, uy = d.vy[i] - s.mean_vy;
    s.kT += 0.5 * M * (ux * ux + uy * uy);
  }
  for (auto& s : k)
    if (s.count) s.kT /= double(s.count);
  return k;
}

}  // namespace trayseg

namespace trayseg {

// FNV-1a hash of the bits of positions and velocities: equal hashes mean
// bit-identical states (used by the determinism test and the benchmark).
inline std::uint64_t state_hash(const DiscState& d) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::vector<double>& v) {
    const unsigned char* p = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t i = 0; i < v.size() * sizeof(double); ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  };
  mix(d.x); mix(d.y); mix(d.vx); mix(d.vy);
  return h;
}

}  // namespace trayseg
