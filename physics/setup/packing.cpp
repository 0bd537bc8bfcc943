// pack_discs (packing.hpp): stage 1, the soft growth with FIRE, is here;
// stage 2, the hard-disc growth, in hard_disc_growth.cpp.
#include "physics/setup/packing.hpp"

#include "physics/model/noise.hpp"
#include "physics/reference/neighbor_list.hpp"
#include "physics/setup/hard_disc_growth.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace trayseg {
namespace {

// Requests up to this area fraction (margin included) go to the soft stage first (1).
constexpr double kSoftStageLimit = 0.80;
// Side of the tiles by which a large soft stage renumbers the discs (cm).
constexpr double kTile = 4.0;

struct Packer {
  const PackingRequest& rq;
  std::size_t n;
  std::vector<double> x, y, vx, vy, fx, fy, r, r_true, x0, y0;
  NeighborList nl;
  double skin;

  bool held(std::size_t i) const { return !rq.fixed.empty() && rq.fixed[i]; }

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
        if (held(i) && held(j)) continue;  // their gap is the caller's
        const double dx = minimum_image_wrapped(x[i] - x[j], rq.Lx), dy = y[i] - y[j];
        const double rc = r[i] + r[j], r2 = dx * dx + dy * dy;
        if (r2 >= rc * rc) continue;
        const double d = std::sqrt(r2);
        const double ov = rc - d;
        worst = std::max(worst, ov / (2.0 * std::min(r[i], r[j])));
        if (d > 0) { f_x += ov * dx / d; f_y += ov * dy / d; }
        else { f_x += ov; }
      }
      const double lo = rq.ylo[i] + r[i], hi = rq.yhi[i] - r[i];
      if (held(i)) { fx[i] = fy[i] = 0; continue; }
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
        if (held(i)) { vx[i] = vy[i] = 0; continue; }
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
};

// Stage 1 from the placed discs of `p`, the radii scaled by `s` (1) to
// begin with: grow by 1% per stage, relaxing after each; true if it ends
// overlap-free at the true radii.
bool soft_growth(Packer& p, double s, std::uint64_t& iterations) {
  const double tol_grow = 0.02;  // overlap / D tolerated while growing
  while (true) {
    for (std::size_t i = 0; i < p.n; ++i) p.r[i] = p.held(i) ? p.r_true[i] : s * p.r_true[i];
    p.rebuild();
    const bool last = s >= 1.0;
    if (!p.relax(last ? 0.0 : tol_grow, last ? 200000 : 20000, iterations)) return false;
    if (last) return true;
    s = std::min(1.0, s * 1.01);  // grow by 1% in radius per stage
  }
}

// The discs in order of the kTile tiles their centres are in (rows of
// tiles along x, then up in y; index order within a tile): order[k] is the
// index of the k-th. A counting sort, O(n + tiles).
std::vector<std::uint32_t> tile_order(const std::vector<double>& x, const std::vector<double>& y, double Lx,
                                      double Ly) {
  const std::size_t n = x.size();
  const std::size_t ntx = std::max<std::size_t>(1, std::size_t(std::ceil(Lx / kTile)));
  const std::size_t nty = std::max<std::size_t>(1, std::size_t(std::ceil(Ly / kTile)));
  auto tile = [&](std::size_t i) {
    const std::size_t tx = std::min(ntx - 1, std::size_t(std::max(0.0, x[i]) / kTile));
    const std::size_t ty = std::min(nty - 1, std::size_t(std::max(0.0, y[i]) / kTile));
    return ty * ntx + tx;
  };
  std::vector<std::uint32_t> start(ntx * nty + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) ++start[tile(i) + 1];
  for (std::size_t t = 0; t + 1 < start.size(); ++t) start[t + 1] += start[t];
  for (std::size_t i = 0; i < n; ++i) order[start[tile(i)]++] = std::uint32_t(i);
  return order;
}

// The request with its discs renumbered: disc k of the result is disc order[k] of rq.
PackingRequest renumbered(const PackingRequest& rq, const std::vector<std::uint32_t>& order) {
  PackingRequest q = rq;
  auto apply = [&](auto& to, const auto& from) {
    if (from.empty()) return;
    for (std::size_t k = 0; k < order.size(); ++k) to[k] = from[order[k]];
  };
  apply(q.diameter, rq.diameter);
  apply(q.ylo, rq.ylo);
  apply(q.yhi, rq.yhi);
  apply(q.fixed, rq.fixed);
  apply(q.x_fixed, rq.x_fixed);
  apply(q.y_fixed, rq.y_fixed);
  return q;
}

}  // namespace

PackingResult pack_discs(const PackingRequest& rq) {
  PackingResult res;
  Packer p(rq);
  const std::size_t n = p.n;
  if (n == 0) { res.ok = true; return res; }
  if (!rq.fixed.empty() && (rq.fixed.size() != n || rq.x_fixed.size() != n || rq.y_fixed.size() != n)) {
    res.message = "fixed, x_fixed and y_fixed must have one entry per disc";
    return res;
  }
  const CounterRng rng(rq.seed);
  double area = 0, area_true = 0;
  for (std::size_t i = 0; i < n; ++i) {
    area += kPi * p.r_true[i] * p.r_true[i];
    area_true += kPi * 0.25 * rq.diameter[i] * rq.diameter[i];
  }
  const double phi = area / (rq.Lx * rq.Ly);            // at the radii with the gap margin
  const double phi_true = area_true / (rq.Lx * rq.Ly);  // at the true radii
  bool packed = false;
  // Stage 1 (up to area fraction 0.80): soft growth with FIRE, fast and well
  // below the jamming of this quasi-static protocol (0.84-0.85 for the
  // paper's mixtures). Discs start at random positions at area fraction 0.4.
  if (phi <= kSoftStageLimit) {
    double s = std::min(1.0, std::sqrt(0.4 / phi));
    for (std::size_t i = 0; i < n; ++i) {
      const Pair2 u = rng.uniform01(0, std::uint32_t(i), NoiseStream::InitPlacement);
      const double rr = s * p.r_true[i];
      p.x[i] = u.x * rq.Lx;
      const double lo = rq.ylo[i] + rr, hi = rq.yhi[i] - rr;
      p.y[i] = hi > lo ? lo + u.y * (hi - lo) : 0.5 * (rq.ylo[i] + rq.yhi[i]);
      if (p.held(i)) { p.x[i] = rq.x_fixed[i]; p.y[i] = rq.y_fixed[i]; }
    }
    if (n >= rq.renumber_from) {
      // Neighbours in memory as on the tray (PackingRequest::renumber_from).
      const std::vector<std::uint32_t> order = tile_order(p.x, p.y, rq.Lx, rq.Ly);
      const PackingRequest tiled = renumbered(rq, order);
      // p's work arrays wait unused meanwhile: their memory goes to q's.
      for (std::vector<double>* a : {&p.vx, &p.vy, &p.fx, &p.fy, &p.r}) std::vector<double>().swap(*a);
      {
        Packer q(tiled);
        for (std::size_t k = 0; k < n; ++k) {
          q.x[k] = p.x[order[k]];
          q.y[k] = p.y[order[k]];
        }
        packed = soft_growth(q, s, res.iterations);
        for (std::size_t k = 0; k < n; ++k) {
          p.x[order[k]] = q.x[k];
          p.y[order[k]] = q.y[k];
        }
      }
      for (std::vector<double>* a : {&p.vx, &p.vy, &p.fx, &p.fy, &p.r}) a->assign(n, 0.0);
    } else {
      packed = soft_growth(p, s, res.iterations);
    }
  }
  // Stage 2 (denser, or if stage 1 jammed): hard-disc growth by event-driven
  // molecular dynamics with swap moves, from a new random start.
  const bool any_held = std::any_of(rq.fixed.begin(), rq.fixed.end(), [](std::uint8_t f) { return f != 0; });
  if (!packed && any_held) {
    res.message = "with discs held in place only area fractions up to " + std::to_string(kSoftStageLimit) +
                  " can be packed, and this packing jammed";
    res.x = p.x;
    res.y = p.y;
    return res;
  }
  if (!packed) {
    const packing_detail::HardDiscGrowth o = packing_detail::grow_hard_discs(rq, p.r_true, phi, rng);
    res.events = o.events;
    p.x = o.x;
    p.y = o.y;
    packed = o.reached;
    res.area_fraction_reached = phi_true * o.s * o.s;
    if (!packed)
      res.message = o.s == 0 ? "random start could not be placed (bands narrower than the discs?)"
                             : "the discs jammed at area fraction " + std::to_string(res.area_fraction_reached) +
                                   " of the requested " + std::to_string(phi_true) +
                                   " (margin included: " + std::to_string(phi) + ")";
  }
  if (packed) res.area_fraction_reached = phi_true;
  // Report the overlap at the true radii (without the gap margin).
  for (std::size_t i = 0; i < n; ++i) p.r[i] = 0.5 * rq.diameter[i];
  p.rebuild();
  res.max_overlap = p.forces();
  // Compressed start: accept small overlaps where the caller allows them.
  if (!packed && rq.max_overlap > 0 && res.area_fraction_reached > 0) {
    if (p.relax(rq.max_overlap, 200000, res.iterations)) {
      packed = true;
      res.compressed = true;
      res.message.clear();
      res.area_fraction_reached = phi_true;
      res.max_overlap = p.forces();
    } else {
      res.max_overlap = p.forces();
      res.message += "; a compressed start still overlaps by " + std::to_string(res.max_overlap) +
                     " D, above the " + std::to_string(rq.max_overlap) + " D allowed";
    }
  }
  res.x = p.x;
  res.y = p.y;
  res.ok = packed;
  if (res.ok && !res.compressed && res.max_overlap > 0) {
    res.ok = false;
    res.message = "overlaps remain after packing";
  }
  return res;
}

}  // namespace trayseg
