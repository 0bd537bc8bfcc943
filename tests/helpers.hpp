// Shared builders for the tests: the paper's model with switches for the
// parts a test isolates, and small hand-made states.
#pragma once

#include "app/studies/accuracy.hpp"
#include "physics/backend.hpp"
#include "physics/analysis/observables.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace trayseg::test {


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

// Two discs of species sa and sb (D = 1 or 0.7 cm) approaching head-on along
// x at relative speed v (cm/s) with equal and opposite momenta, their
// surfaces `gap` apart (cm); sb < 0: one disc falling on the wall y = 0.
inline DiscState head_on_pair(const Model& m, int sa, int sb, double v, double gap) {
  const double Da = sa == 0 ? 1.0 : 0.7, Db = sb == 0 ? 1.0 : 0.7;
  DiscState d;
  if (sb < 0) {
    add_disc(d, sa, Da, 20.0, Da / 2 + gap, 0.0, -v);
  } else {
    const double Ma = m.species[sa].mass, Mb = m.species[sb].mass;
    add_disc(d, sa, Da, 20.0 - Da / 2 - gap / 2, 10.0, v * Mb / (Ma + Mb), 0.0);
    add_disc(d, sb, Db, 20.0 + Db / 2 + gap / 2, 10.0, -v * Ma / (Ma + Mb), 0.0);
  }
  return d;
}

// Sums of M v_a^2 per species over velocity components and samples: the
// noise-only temperature tests' statistics.
struct EnergyMoments {
  double sum[2] = {0, 0}, sum2[2] = {0, 0}, count[2] = {0, 0};
  void add(const DiscState& s, const Model& m) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int sp = s.species[i];
      for (double v : {s.vx[i], s.vy[i]}) {
        const double e = m.species[sp].mass * v * v;
        sum[sp] += e;
        sum2[sp] += e * e;
        count[sp] += 1;
      }
    }
  }
  double mean(int sp) const { return sum[sp] / count[sp]; }
  double variance(int sp) const { return sum2[sp] / count[sp] - mean(sp) * mean(sp); }
};

// Least-squares fit of a sin(wt) + b cos(wt) + c: amplitude and lag behind
// sin(w t) (rad); the one `trayseg accuracy` uses (app/studies/accuracy.hpp).
using Fit = trayseg::accuracy::Sinusoid;
using trayseg::accuracy::fit_sinusoid;

// Standard output of a shell command.
inline std::string run_capture(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return "";
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p.get())) out += buf;
  return out;
}

}  // namespace trayseg::test
