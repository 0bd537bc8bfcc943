// The first half of the reference step (B A O A, reference_backend.cpp) for
// a range of discs, several discs at once in the SIMD lanes of the widest
// instruction set this CPU has (Google Highway, chosen at run time; the
// default build stays portable). Each lane does the scalar loop's
// operations in the scalar loop's order, each one IEEE-rounded (the file is
// built with -ffp-contract=off: no fused multiply-add), and the noise's
// Philox words are integers, so every instruction set gives the bits of
// the scalar loop: the same bits on machines of different SIMD widths
// (tests/physics/reference/test_first_half_lanes.cpp runs every target
// this machine has). Uniform noise or none; Gaussian noise (Box-Muller)
// stays in the scalar loop.
#pragma once

#include "physics/model/constants.hpp"
#include "physics/model/tray_bath.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace trayseg {

struct FirstHalfLanes {
  std::size_t lo = 0, hi = 0;  // the discs [lo, hi) (index)
  const double *x = nullptr, *y = nullptr, *vx = nullptr, *vy = nullptr;  // state in (cm, cm/s)
  double *x_out = nullptr, *y_out = nullptr, *vx_out = nullptr, *vy_out = nullptr;  // state out (cm, cm/s)
  const double *fx = nullptr, *fy = nullptr;  // forces at the state in (dyn)
  const double *x0 = nullptr, *y0 = nullptr;  // positions at the last neighbour-list build (cm)
  const std::uint8_t* species = nullptr;      // 0 small, 1 big
  const std::uint8_t* fixed = nullptr;        // (bool) held in place
  const std::uint32_t* id = nullptr;          // the caller's disc numbers: the noise's Philox index
  double hdt = 0;                             // dt/2 (s)
  bool pending = false;                       // (bool) the previous step's last kick is still to apply
  double inv_mass[kSpeciesCount] = {};        // 1/M (1/g)
  // The exact drag-and-noise update (TrayBath::apply) of step `step`.
  double decay[kSpeciesCount] = {};           // e^{-dt/tau} (1)
  double sigma_v[kSpeciesCount] = {};         // noise's velocity kick (cm/s per unit variate)
  double u_begin[kSpeciesCount] = {}, u_end[kSpeciesCount] = {};  // free-disc velocity (cm/s)
  bool noise = false;                         // (bool) uniform noise on
  std::uint32_t key[2] = {};                  // Philox key: the run's seed (CounterRng)
  std::uint64_t step = 0;                     // Philox counter (steps)
};

// Sets a's drag-and-noise fields (decay .. step) to `bath`'s update of
// step `step`, whose per-step constants are `k` (bath.coefficients(step)).
void set_bath_step(FirstHalfLanes& a, const TrayBath& bath, const TrayBath::StepCoefficients& k,
                   std::uint64_t step);

// Writes the state out of discs [lo, hi) and returns their largest squared
// displacement since the last list build (cm^2), as the scalar loop does.
double first_half_lanes(const FirstHalfLanes& a);

// The instruction set first_half_lanes uses on this machine (e.g. "AVX2").
std::string simd_target();
// Highway's version and that instruction set, for --version and summary.json.
std::string simd_library();

}  // namespace trayseg
