#include "packing.hpp"

#include "neighbor_list.hpp"
#include "noise.hpp"

#include <algorithm>
#include <cmath>

namespace trayseg {
namespace {

struct Packer {
  const PackingRequest& rq;
  std::size_t n;
  std::vector<double> x, y, vx, vy, fx, fy, r, r_true, x0, y0;
  NeighborList nl;
  double skin;

  explicit Packer(const PackingRequest& q) : rq(q), n(q.diameter.size()) {
    x.resize(n); y.resize(n); vx.assign(n, 0); vy.assign(n, 0); fx.resize(n); fy.resize(n);
    r.resize(n); r_true.resize(n);
    double rmin = 1e300;
    for (std::size_t i = 0; i < n; ++i) {
      r_true[i] = 0.5 * q.diameter[i] * (1.0 + q.gap);
      rmin = std::min(rmin, r_true[i]);
    }
    skin = 0.4 * rmin;
  }

  void rebuild() {
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = std::fmod(x[i], rq.Lx);
      if (x[i] < 0) x[i] += rq.Lx;
    }
    x0 = x; y0 = y;
    nl.build(x.data(), y.data(), r.data(), n, rq.Lx, rq.Ly, skin);
  }

  void maybe_rebuild() {
    double m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = x[i] - x0[i], dy = y[i] - y0[i];
      m = std::max(m, dx * dx + dy * dy);
    }
    if (m > 0.25 * skin * skin) rebuild();
  }

  // Harmonic overlap forces; returns the largest overlap relative to D.
  double forces() {
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double f_x = 0, f_y = 0;
      for (const std::uint32_t* p = nl.begin(i); p != nl.end(i); ++p) {
        const std::uint32_t j = *p;
        const double dx = minimum_image(x[i] - x[j], rq.Lx), dy = y[i] - y[j];
        const double rc = r[i] + r[j], r2 = dx * dx + dy * dy;
        if (r2 >= rc * rc) continue;
        const double d = std::sqrt(r2);
        const double ov = rc - d;
        worst = std::max(worst, ov / (2.0 * std::min(r[i], r[j])));
        if (d > 0) { f_x += ov * dx / d; f_y += ov * dy / d; }
        else { f_x += ov; }
      }
      const double lo = rq.ylo[i] + r[i], hi = rq.yhi[i] - r[i];
      if (y[i] < lo) { f_y += lo - y[i]; worst = std::max(worst, (lo - y[i]) / (2 * r[i])); }
      if (y[i] > hi) { f_y -= y[i] - hi; worst = std::max(worst, (y[i] - hi) / (2 * r[i])); }
      fx[i] = f_x; fy[i] = f_y;
    }
    return worst;
  }

  // FIRE until the largest overlap is below tol; false if it stalls.
  bool relax(double tol, std::uint64_t max_iter, std::uint64_t& iters) {
    const double dt0 = 0.05 * skin, dtmax = 0.5 * skin;
    double dt = dt0, alpha = 0.1;
    int positive = 0;
    std::fill(vx.begin(), vx.end(), 0.0);
    std::fill(vy.begin(), vy.end(), 0.0);
    double worst = forces();
    for (std::uint64_t it = 0; it < max_iter; ++it) {
      if (worst <= tol) return true;
      ++iters;
      double P = 0, vv = 0, ff = 0;
      for (std::size_t i = 0; i < n; ++i) {
        P += fx[i] * vx[i] + fy[i] * vy[i];
        vv += vx[i] * vx[i] + vy[i] * vy[i];
        ff += fx[i] * fx[i] + fy[i] * fy[i];
      }
      const double scale = ff > 0 ? std::sqrt(vv / ff) : 0;
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] = (1 - alpha) * vx[i] + alpha * fx[i] * scale;
        vy[i] = (1 - alpha) * vy[i] + alpha * fy[i] * scale;
      }
      if (P > 0) {
        if (++positive > 5) { dt = std::min(dt * 1.1, dtmax); alpha *= 0.99; }
      } else {
        positive = 0; dt *= 0.5; alpha = 0.1;
        std::fill(vx.begin(), vx.end(), 0.0);
        std::fill(vy.begin(), vy.end(), 0.0);
      }
      // Semi-implicit Euler with a cap on the step length (a fraction of the skin).
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] += dt * fx[i]; vy[i] += dt * fy[i];
        double sx = dt * vx[i], sy = dt * vy[i];
        const double s2 = sx * sx + sy * sy, cap = 0.2 * skin;
        if (s2 > cap * cap) { const double c = cap / std::sqrt(s2); sx *= c; sy *= c; }
        x[i] += sx; y[i] += sy;
      }
      maybe_rebuild();
      worst = forces();
    }
    return worst <= tol;
  }

  // Smallest ratio (centre distance) / (r_i + r_j) over pairs, and the same
  // for walls ((distance to band edge) / r_i): > 1 means no overlap.
  double min_clearance() const {
    double m = 1e300;
    for (std::size_t i = 0; i < n; ++i) {
      for (const std::uint32_t* p = nl.begin(i); p != nl.end(i); ++p) {
        const std::uint32_t j = *p;
        const double dx = minimum_image(x[i] - x[j], rq.Lx), dy = y[i] - y[j];
        m = std::min(m, std::sqrt(dx * dx + dy * dy) / (r[i] + r[j]));
      }
      m = std::min(m, (y[i] - rq.ylo[i]) / r[i]);
      m = std::min(m, (rq.yhi[i] - y[i]) / r[i]);
    }
    return m;
  }

  bool fits(std::size_t i, double xi, double yi) const {
    if (yi - r[i] < rq.ylo[i] || yi + r[i] > rq.yhi[i]) return false;
    for (const std::uint32_t* p = nl.begin(i); p != nl.end(i); ++p) {
      const std::uint32_t j = *p;
      const double dx = minimum_image(xi - x[j], rq.Lx), dy = yi - y[j];
      const double rc = r[i] + r[j];
      if (dx * dx + dy * dy < rc * rc) return false;
    }
    return true;
  }

  // Hard-disc Monte Carlo compression from an overlap-free state at scale s:
  // random single-disc moves (rejected on overlap) let the discs rearrange,
  // and after every sweep the radii grow by part of the free clearance.
  // Returns the scale reached (1 = target).
  double mc_compress(double s, const CounterRng& rng, std::uint64_t max_sweeps, std::uint64_t& iters) {
    double step = 0.05 * skin;  // trial displacement (cm), adapted to ~30% acceptance
    for (std::uint64_t sweep = 0; sweep < max_sweeps && s < 1.0; ++sweep) {
      ++iters;
      std::size_t accepted = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const Pair2 u = rng.uniform01(sweep + 1, std::uint32_t(i), NoiseStream::InitPlacement);
        const double xi = x[i] + step * (2 * u.x - 1), yi = y[i] + step * (2 * u.y - 1);
        if (fits(i, xi, yi)) { x[i] = xi; y[i] = yi; ++accepted; }
      }
      const double acc = double(accepted) / double(n);
      step *= acc > 0.3 ? 1.05 : 0.95;
      step = std::min(step, 0.2 * skin);
      maybe_rebuild();
      const double c = min_clearance();
      if (c > 1.0) {
        const double grow = std::min(1.0 + 0.5 * (c - 1.0), 1.0005);
        s = std::min(1.0, s * grow);
        for (std::size_t i = 0; i < n; ++i) r[i] = s * r_true[i];
      }
    }
    return s;
  }

  // Soft discs with thermal agitation while the radii grow from scale s to 1:
  // Langevin dynamics (unit masses, the harmonic overlap force, temperature
  // T in units of the overlap energy, cm^2). Overlaps are allowed on the way,
  // so growth is not held back by the closest pair, and the noise lets the
  // discs leave jammed arrangements (the big discs order locally).
  void thermal_compress(double s, double T, std::uint64_t steps, const CounterRng& rng,
                        std::uint64_t& iters) {
    const double dt = 0.1, gamma = 0.5;
    const double c1 = std::exp(-gamma * dt), c2 = std::sqrt(T * (1 - c1 * c1));
    const double growth = std::pow(1.0 / s, 1.0 / double(steps));
    std::fill(vx.begin(), vx.end(), 0.0);
    std::fill(vy.begin(), vy.end(), 0.0);
    for (std::uint64_t k = 0; k < steps; ++k) {
      ++iters;
      s = k + 1 == steps ? 1.0 : s * growth;
      for (std::size_t i = 0; i < n; ++i) r[i] = s * r_true[i];
      forces();
      for (std::size_t i = 0; i < n; ++i) {
        const Pair2 g = rng.pair(k, std::uint32_t(i), NoiseStream::InitPlacement,
                                 NoiseDistribution::Uniform);
        vx[i] = (vx[i] + dt * fx[i]) * c1 + c2 * g.x;
        vy[i] = (vy[i] + dt * fy[i]) * c1 + c2 * g.y;
        x[i] += dt * vx[i];
        y[i] += dt * vy[i];
      }
      maybe_rebuild();
    }
  }
};

}  // namespace

PackingResult pack_discs(const PackingRequest& rq) {
  PackingResult res;
  Packer p(rq);
  const std::size_t n = p.n;
  if (n == 0) { res.ok = true; return res; }
  const CounterRng rng(rq.seed);
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) area += 3.14159265358979323846 * p.r_true[i] * p.r_true[i];
  const double phi = area / (rq.Lx * rq.Ly);
  // Start where random placement is easy (area fraction 0.4), grow from there.
  double s = std::min(1.0, std::sqrt(0.4 / phi));
  for (std::size_t i = 0; i < n; ++i) {
    const Pair2 u = rng.uniform01(0, std::uint32_t(i), NoiseStream::InitPlacement);
    const double rr = s * p.r_true[i];
    p.x[i] = u.x * rq.Lx;
    const double lo = rq.ylo[i] + rr, hi = rq.yhi[i] - rr;
    p.y[i] = hi > lo ? lo + u.y * (hi - lo) : 0.5 * (rq.ylo[i] + rq.yhi[i]);
  }
  // Stage 1: soft growth with FIRE. Cheap, and enough below jamming (~0.84).
  const double tol_grow = 0.02;  // overlap / D tolerated while growing
  double s_ok = 0;               // last scale relaxed to an overlap-free state
  while (true) {
    for (std::size_t i = 0; i < n; ++i) p.r[i] = s * p.r_true[i];
    p.rebuild();
    const bool last = s >= 1.0;
    if (!p.relax(last ? 0.0 : tol_grow, last ? 200000 : 20000, res.iterations)) break;
    if (last) { res.ok = true; break; }
    s_ok = s;
    s = std::min(1.0, s * 1.01);  // grow by 1% in radius per stage
  }
  // Stage 2, above jamming of the quasi-static protocol (about 0.84 here):
  // thermal compression from the last relaxed state, then FIRE again.
  if (!res.ok && s_ok > 0) {
    for (int attempt = 0; attempt < 3 && !res.ok; ++attempt) {
      const std::uint64_t steps = std::uint64_t(100000) << attempt;
      p.thermal_compress(s_ok, 1e-4, steps, rng, res.iterations);
      for (std::size_t i = 0; i < n; ++i) p.r[i] = p.r_true[i];
      p.rebuild();
      res.ok = p.relax(0.0, 200000, res.iterations);
    }
  }
  if (!res.ok && res.message.empty())
    res.message = "the discs jammed before reaching area fraction " + std::to_string(phi);
  // Report the overlap at the true radii (without the gap margin).
  for (std::size_t i = 0; i < n; ++i) p.r[i] = 0.5 * rq.diameter[i];
  p.rebuild();
  res.max_overlap = p.forces();
  res.x = p.x;
  res.y = p.y;
  if (res.ok && res.max_overlap > 0) {
    res.ok = false;
    res.message = "overlaps remain after packing";
  }
  return res;
}

}  // namespace trayseg
