// The model of the paper as numbers: the discs' state and the resolved
// physical parameters every backend is made from (cgs units).
#pragma once

#include "physics/model/constants.hpp"
#include "physics/model/contact_law.hpp"
#include "physics/model/tray_bath.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace trayseg {

// Discs as structure of arrays. Species 0 = big, 1 = small.
struct DiscState {
  std::vector<double> x, y;      // position (cm); x in [0, Lx), y in [0, Ly]
  std::vector<double> vx, vy;    // velocity (cm/s), lab frame
  std::vector<double> diameter;  // D (cm)
  std::vector<std::uint8_t> species;
  std::vector<std::uint8_t> fixed;  // 1: held in place, not integrated

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    x.resize(n); y.resize(n); vx.resize(n); vy.resize(n);
    diameter.resize(n); species.resize(n); fixed.resize(n);
  }
};

// Resolved physical parameters, shared by all backends. cgs units.
struct Model {
  double Lx = 40;           // periodic tray length (cm)
  double Ly = 20;           // distance between the walls (cm)
  TrayDrive drive;          // amplitude (cm), frequency (Hz)
  double kn = 2e5;          // contact spring constant (g/s^2)
  double restitution = 0.8; // normal restitution e, all pairs and walls (1)
  double Gamma = 0.2;       // noise strength (g^2 cm^2 s^-3)
  NoiseDistribution noise_distribution = NoiseDistribution::Uniform;  // of the unit-variance variates (no unit), as the scenario default
  double dt = 6e-6;         // time step (s)
  std::uint64_t seed = 1;   // keys every random number (integer, no unit)
  std::array<TrayBath::SpeciesParams, kSpeciesCount> species{{{1.0, 0.28}, {0.03, 0.34}}};  // mass (g), drag (g/s)

  PairCoefficients pair(int a, int b) const {
    return pair_coefficients(kn, restitution, effective_mass(species[a].mass, species[b].mass));
  }
  // A wall, or a disc held fixed, is an infinite mass.
  PairCoefficients wall(int a) const {
    return pair_coefficients(kn, restitution, species[a].mass);
  }
  TrayBath bath() const {
    return TrayBath(drive, species, Gamma, dt, seed, noise_distribution);
  }
};

// The contacts that bound the time step: the pair or wall contact with the
// smallest stability_limit (contact_law.hpp) and the shortest contact time.
struct ContactLimits {
  double stability_limit = 0;   // of the stiffest contact (s)
  std::string stiffest;         // its name: "small-small", "big-wall", ...
  double min_contact_time = 0;  // of the fastest contact (s)
};
inline ContactLimits contact_limits(const Model& m) {
  ContactLimits c;
  c.stability_limit = c.min_contact_time = 1e300;
  for (int a = 0; a < kSpeciesCount; ++a)
    for (int b = a; b <= kSpeciesCount; ++b) {  // b = kSpeciesCount: the wall
      const PairCoefficients p = b == kSpeciesCount ? m.wall(a) : m.pair(a, b);
      if (stability_limit(p) < c.stability_limit) {
        c.stability_limit = stability_limit(p);
        c.stiffest = std::string(species_name(a)) + "-" + (b == kSpeciesCount ? "wall" : species_name(b));
      }
      c.min_contact_time = std::min(c.min_contact_time, p.contact_time);
    }
  return c;
}

}  // namespace trayseg
