// The disc-tray interaction, eqs. (2)-(3): viscous drag toward the tray
// velocity plus white noise. Both backends use this one unit.
//
// Over one step the drag-and-noise part of the equation of motion,
//   M dv = -mu (v - v_tray(t)) dt + dW,  <dW^2> = 2 Gamma dt per component,
// is an Ornstein-Uhlenbeck process that is integrated exactly: with
// c = mu / M = 1/tau and u(t) the steady velocity of a free disc (eq. 5),
//   v(t + dt) = u(t + dt) + (v(t) - u(t)) e^{-c dt} + sigma_v N(0,1),
//   sigma_v^2 = Gamma / (mu M) (1 - e^{-2 c dt}).
// The impulse M sigma_v equals sqrt(2 Gamma dt) to first order in dt/tau
// (relative difference dt/tau = 7e-5 for small discs at dt = 6 us); this form
// keeps kT = Gamma/mu exact at any dt and the free-disc response exact.
#pragma once

#include "physics/model/constants.hpp"
#include "physics/model/noise.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace trayseg {

struct TrayDrive {
  double amplitude = 0;  // A (cm)
  double frequency = 0;  // nu (Hz)

  double omega() const { return 2.0 * kPi * frequency; }  // w_d (1/s)
  // v_tray(t) = A w_d sin(w_d t) (cm/s)
  double velocity(double t) const { return amplitude * omega() * std::sin(omega() * t); }
  // x_tray(t) = -A cos(w_d t) (cm)
  double position(double t) const { return -amplitude * std::cos(omega() * t); }
};

// Steady response of a free disc with relaxation time tau (s) to the drive.
struct FreeResponse {
  double velocity_amplitude = 0;  // U = c V / sqrt(c^2 + w^2) (cm/s)
  double lag = 0;                 // phase lag behind v_tray, atan(w tau) (rad)
  double omega = 0;               // w_d (1/s)
  // u(t) = U sin(w t - lag) (cm/s)
  double velocity(double t) const { return velocity_amplitude * std::sin(omega * t - lag); }
};

inline FreeResponse free_response(const TrayDrive& d, double tau) {
  FreeResponse r;
  r.omega = d.omega();
  const double c = 1.0 / tau, w = r.omega, V = d.amplitude * w;
  if (V == 0) return r;  // no drive: the disc rests (also avoids 0/0 when w = 0)
  r.velocity_amplitude = c * V / std::hypot(c, w);
  r.lag = std::atan2(w, c);
  return r;
}

class TrayBath {
 public:
  struct SpeciesParams {
    double mass = 1;  // M (g)
    double drag = 1;  // mu (g/s)
  };

  TrayBath(const TrayDrive& drive, const std::array<SpeciesParams, kSpeciesCount>& species,
           double Gamma, double dt, std::uint64_t seed, NoiseDistribution dist)
      : drive_(drive), dt_(dt), rng_(seed), dist_(dist), noise_on_(Gamma > 0) {
    for (int s = 0; s < kSpeciesCount; ++s) {
      const double tau = species[s].mass / species[s].drag;
      response_[s] = free_response(drive, tau);
      decay_[s] = std::exp(-dt / tau);
      sigma_v_[s] = std::sqrt(Gamma / (species[s].drag * species[s].mass) *
                              (-std::expm1(-2.0 * dt / tau)));
    }
  }

  // Per-step constants: the steady velocity at the start and end of step n.
  struct StepCoefficients {
    std::array<double, kSpeciesCount> u_begin{}, u_end{};
  };
  StepCoefficients coefficients(std::uint64_t step) const {
    StepCoefficients k;
    const double t0 = double(step) * dt_, t1 = double(step + 1) * dt_;
    for (int s = 0; s < kSpeciesCount; ++s) {
      k.u_begin[s] = response_[s].velocity(t0);
      k.u_end[s] = response_[s].velocity(t1);
    }
    return k;
  }

  // Exact drag-and-noise update of one disc over step n (velocities in cm/s).
  void apply(const StepCoefficients& k, int species, std::uint32_t disc, std::uint64_t step,
             double& vx, double& vy) const {
    const double a = decay_[species];
    vx = k.u_end[species] + (vx - k.u_begin[species]) * a;
    vy = vy * a;
    if (noise_on_) {
      const Pair2 g = rng_.pair(step, disc, NoiseStream::TrayNoise, dist_);
      vx += sigma_v_[species] * g.x;
      vy += sigma_v_[species] * g.y;
    }
  }

  // The update's constants, for a vectorised copy of apply()
  // (physics/reference/first_half_lanes.hpp).
  double decay(int species) const { return decay_[species]; }      // e^{-dt/tau} (1)
  double sigma_v(int species) const { return sigma_v_[species]; }  // velocity kick per unit variate (cm/s)
  NoiseDistribution distribution() const { return dist_; }
  const CounterRng& rng() const { return rng_; }

  const TrayDrive& drive() const { return drive_; }
  double dt() const { return dt_; }
  bool noise_on() const { return noise_on_; }

 private:
  TrayDrive drive_;
  double dt_;
  CounterRng rng_;
  NoiseDistribution dist_;
  bool noise_on_;
  std::array<FreeResponse, kSpeciesCount> response_{};
  std::array<double, kSpeciesCount> decay_{}, sigma_v_{};
};

}  // namespace trayseg
