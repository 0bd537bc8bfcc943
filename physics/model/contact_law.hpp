// The normal contact law of the paper, eq. (1): a linear spring-dashpot
//   f_n = k_n d n_ij - gamma_n m_eff v_n,ij
// with gamma_n chosen per pair so that the normal restitution is exactly e.
// Units: cgs throughout (cm, g, s).
#pragma once

#include "physics/model/constants.hpp"

#include <cmath>

namespace trayseg {

// Coefficients of one pair type (two species, or a species and a wall).
struct PairCoefficients {
  double kn = 0;         // spring constant (g/s^2)
  double gamma_meff = 0; // dashpot gamma_n * m_eff (g/s): force = gamma_meff * v_n
  double omega = 0;      // damped angular frequency w of the contact (1/s)
  double contact_time = 0;  // t_c = pi / w (s): duration of an isolated collision
  double omega0 = 0;     // undamped angular frequency sqrt(kn / m_eff) (1/s)
};

// m_eff = Mi Mj / (Mi + Mj); a wall or a fixed disc is an infinite mass (pass
// INFINITY), which gives m_eff = Mi.
inline double effective_mass(double mi, double mj) {
  if (std::isinf(mi)) return mj;
  if (std::isinf(mj)) return mi;
  return mi * mj / (mi + mj);
}

// physics.md: L = -ln e, w = sqrt(kn/m_eff) / sqrt(1 + L^2/pi^2),
// gamma_n = 2 L w / pi, t_c = pi / w.
inline PairCoefficients pair_coefficients(double kn, double restitution, double m_eff) {
  const double pi = kPi;
  const double L = -std::log(restitution);
  PairCoefficients c;
  c.kn = kn;
  c.omega0 = std::sqrt(kn / m_eff);
  c.omega = c.omega0 / std::sqrt(1.0 + L * L / (pi * pi));
  c.gamma_meff = 2.0 * L * c.omega / pi * m_eff;
  c.contact_time = pi / c.omega;
  return c;
}

// Largest stable time step (s) of velocity Verlet for one damped contact:
// 2 / w0 * (sqrt(1 + z^2) - z), z = damping ratio gamma_n / (2 w0).
// A disc squeezed by several contacts at once is stiffer; the warning
// threshold t_c / 20 keeps runs far from this bound.
inline double stability_limit(const PairCoefficients& c) {
  const double z = c.gamma_meff / c.kn * c.omega0 / 2.0;  // gamma/(2 w0) with gamma = gamma_meff/m_eff
  return 2.0 / c.omega0 * (std::sqrt(1.0 + z * z) - z);
}

// Normal force along n (dyn; positive = repulsive) for overlap d (cm) and
// normal relative velocity vn = (v_i - v_j) . n (cm/s), n pointing to i;
// gamma_meff = gamma_n m_eff of the pair (g/s). No clamp at zero: the paper's
// law, and the one for which e is exact.
inline double normal_force(double kn, double gamma_meff, double overlap, double vn) {
  return kn * overlap - gamma_meff * vn;
}

}  // namespace trayseg
