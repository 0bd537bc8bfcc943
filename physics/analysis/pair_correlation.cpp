// The pair correlation g(r) of the big discs, its liquid/crystal test, and
// the bond order psi_6 (analysis.hpp).
#include "physics/analysis/analysis.hpp"

#include "physics/analysis/pair_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace trayseg {

using namespace analysis_detail;

// ---------------------------------------------------------------------------
// g(r)

namespace {

// Fraction of the circle of radius r about height y inside the band [a, b]:
// the measure of {theta : a <= y + r sin(theta) <= b} / (2 pi), using
// |{sin(theta) <= s}| = pi + 2 asin(s) for s in [-1, 1].
double circle_fraction_in_band(double r, double y, double a, double b) {
  if (r <= 0) return 1.0;
  auto clip = [](double s) { return std::min(1.0, std::max(-1.0, s)); };
  const double lo = clip((a - y) / r), hi = clip((b - y) / r);
  return (2 * std::asin(hi) - 2 * std::asin(lo)) / (2 * kPi);
}

// integral_{r1}^{r2} 2 pi r f(r, y) dr by Simpson's rule.
double clipped_annulus_area(double r1, double r2, double y, double a, double b) {
  const double rm = 0.5 * (r1 + r2);
  auto w = [&](double r) { return 2 * kPi * r * circle_fraction_in_band(r, y, a, b); };
  return (r2 - r1) / 6.0 * (w(r1) + 4 * w(rm) + w(r2));
}

void finish_g(PairCorrelation& p) {
  const std::size_t n = p.pairs.size();
  p.g.assign(n, 0.0);
  p.g_error.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double e = p.expected[k];
    if (!(e > 0)) {
      p.g[k] = kNaN;
      p.g_error[k] = kNaN;
      continue;
    }
    p.g[k] = p.pairs[k] / e;
    p.g_error[k] = p.pairs[k] > 0 ? std::sqrt(2 * p.pairs[k]) / e : std::sqrt(2 / e);
  }
}

}  // namespace

void PairCorrelation::add(const PairCorrelation& o) {
  if (frames == 0 && pairs.empty()) {
    *this = o;
    return;
  }
  if (o.pairs.size() != pairs.size() || std::fabs(o.bin_width - bin_width) > 1e-12 * bin_width)
    throw std::invalid_argument("PairCorrelation::add: different binning");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pairs[k] += o.pairs[k];
    expected[k] += o.expected[k];
  }
  count += o.count;
  frames += o.frames;
  finish_g(*this);
}

PairCorrelation big_pair_correlation(const DiscState& d, double Lx, double Ly,
                                     const PairCorrelationOptions& o) {
  if (!(o.bin_width > 0) || !(o.r_max > o.bin_width))
    throw std::invalid_argument("big_pair_correlation: need 0 < bin_width < r_max");
  PairCorrelation p;
  const auto big = species_indices(d, 0);
  p.count = big.size();
  p.frames = 1;
  if (big.empty()) return p;
  p.D_b = mean_diameter(d, big);
  const double a = 0.5 * p.D_b, b = Ly - 0.5 * p.D_b;
  if (!(b > a)) throw std::invalid_argument("big_pair_correlation: Ly is not larger than D_b");
  p.bin_width = o.bin_width * p.D_b;
  const double rmax_wanted = std::min(o.r_max * p.D_b, 0.5 * Lx);
  const std::size_t nb = std::size_t(std::floor(rmax_wanted / p.bin_width + 1e-9));
  if (nb == 0) throw std::invalid_argument("big_pair_correlation: no bin fits below Lx/2");
  const double rmax = double(nb) * p.bin_width;
  p.r.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) p.r[k] = (double(k) + 0.5) * p.bin_width;
  p.pairs.assign(nb, 0.0);
  p.expected.assign(nb, 0.0);
  for_each_close_pair(d, big, Lx, Ly, rmax,
                      [&](std::uint32_t, std::uint32_t, double, double, double r2) {
                        const std::size_t k = std::size_t(std::sqrt(r2) / p.bin_width);
                        if (k < nb) p.pairs[k] += 2;
                      });
  // Ideal-gas counts: references far enough from both walls see whole annuli.
  const double rho = double(big.size() - 1) / (Lx * (b - a));
  std::size_t interior = 0;
  for (auto i : big) {
    const double y = std::min(b, std::max(a, d.y[i]));
    if (y - rmax >= a && y + rmax <= b) {
      ++interior;
      continue;
    }
    for (std::size_t k = 0; k < nb; ++k)
      p.expected[k] += rho * clipped_annulus_area(double(k) * p.bin_width,
                                                  double(k + 1) * p.bin_width, y, a, b);
  }
  for (std::size_t k = 0; k < nb; ++k) {
    const double r1 = double(k) * p.bin_width, r2 = r1 + p.bin_width;
    p.expected[k] += rho * double(interior) * kPi * (r2 * r2 - r1 * r1);
  }
  finish_g(p);
  return p;
}

const char* to_string(Structure s) {
  switch (s) {
    case Structure::Liquid: return "liquid";
    case Structure::Crystal: return "crystal";
    default: return "none";
  }
}

StructureTest classify_structure(const PairCorrelation& p) {
  StructureTest t;
  const std::size_t n = p.pairs.size();
  if (n < 3 || !(p.D_b > 0)) return t;
  // 1-2-1 smoothing of g (weights renormalised at the ends; bins without
  // expected counts left out), errors propagated.
  std::vector<double> gs(n, kNaN), es(n, kNaN), rr(n);
  for (std::size_t k = 0; k < n; ++k) {
    rr[k] = p.r[k] / p.D_b;
    double wg = 0, we = 0, ws = 0;
    for (std::size_t j = (k == 0 ? 0 : k - 1); j <= std::min(n - 1, k + 1); ++j) {
      if (!std::isfinite(p.g[j])) continue;
      const double w = j == k ? 2.0 : 1.0;
      wg += w * p.g[j];
      we += w * w * p.g_error[j] * p.g_error[j];
      ws += w;
    }
    if (ws > 0) {
      gs[k] = wg / ws;
      es[k] = std::sqrt(we) / ws;
    }
  }
  // Position: the bin of the largest raw g among k-1..k+1 (the smoothing
  // shifts a peak at a hard edge, such as contact, by a bin).
  auto at = [&](std::size_t k) {
    std::size_t kr = k;
    for (std::size_t j = (k == 0 ? 0 : k - 1); j <= std::min(n - 1, k + 1); ++j)
      if (p.g[j] > p.g[kr]) kr = j;
    return GrPeak{rr[kr], gs[k], es[k]};
  };
  auto is_local_max = [&](std::size_t k) {
    return k > 0 && k + 1 < n && gs[k] > gs[k - 1] && gs[k] >= gs[k + 1];
  };
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (is_local_max(k) && gs[k] > 1 + std::max(0.1, 3 * es[k])) t.peaks.push_back(at(k));
  // First peak.
  std::size_t kf = n;
  for (std::size_t k = 0; k < n; ++k)
    if (rr[k] >= 0.8 && rr[k] <= 1.3 && (kf == n || gs[k] > gs[kf])) kf = k;
  if (kf < n) t.first = at(kf);
  // sqrt(3) candidate, the peak after it and the dip between.
  std::size_t ks = n;
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (rr[k] >= 1.60 && rr[k] <= 1.86 && is_local_max(k) && (ks == n || gs[k] > gs[ks])) ks = k;
  if (ks < n) {
    std::size_t k2 = n;
    for (std::size_t k = ks + 1; k < n && rr[k] <= 2.25; ++k)
      if (k2 == n || gs[k] > gs[k2]) k2 = k;
    if (k2 < n && k2 > ks + 1) {
      std::size_t kd = ks + 1;
      for (std::size_t k = ks + 1; k < k2; ++k)
        if (gs[k] < gs[kd]) kd = k;
      t.sqrt3 = at(ks);
      t.second = at(k2);
      t.dip = gs[kd];
      const bool lower_is_sqrt3 = gs[ks] <= gs[k2];
      const double lower = lower_is_sqrt3 ? gs[ks] : gs[k2];
      const double lower_err = lower_is_sqrt3 ? es[ks] : es[k2];
      t.sqrt3_prominence = lower - t.dip;
      const double need = std::max(0.1, 3 * std::sqrt(lower_err * lower_err + es[kd] * es[kd]));
      t.has_sqrt3_peak = t.sqrt3_prominence >= need && gs[ks] > 1.0;
    } else {
      t.sqrt3 = at(ks);
    }
  }
  if (kf < n && gs[kf] >= 1 + std::max(0.2, 3 * es[kf]))
    t.phase = t.has_sqrt3_peak ? Structure::Crystal : Structure::Liquid;
  return t;
}

// ---------------------------------------------------------------------------
// psi_6

BondOrder big_bond_order(const DiscState& d, double Lx, double Ly, double cutoff_factor) {
  if (!(cutoff_factor > 0)) throw std::invalid_argument("big_bond_order: cutoff_factor must be > 0");
  BondOrder b;
  const auto big = species_indices(d, 0);
  struct Sum { double re = 0, im = 0; std::uint32_t n = 0; };
  std::vector<Sum> acc(d.size());
  double dmax = 0;
  for (auto i : big) dmax = std::max(dmax, d.diameter[i]);
  for_each_close_pair(d, big, Lx, Ly, cutoff_factor * dmax,
                      [&](std::uint32_t i, std::uint32_t j, double dx, double dy, double r2) {
                        const double c = cutoff_factor * 0.5 * (d.diameter[i] + d.diameter[j]);
                        if (!(r2 < c * c)) return;
                        // exp(6 i theta) of r_j - r_i = (-dx, -dy); for r_i - r_j the
                        // angle differs by pi, and 6 pi leaves it unchanged.
                        const double th = std::atan2(dy, dx);
                        const double c6 = std::cos(6 * th), s6 = std::sin(6 * th);
                        for (const std::uint32_t k : {i, j}) {
                          acc[k].re += c6;
                          acc[k].im += s6;
                          ++acc[k].n;
                        }
                      });
  double gr = 0, gi = 0, loc = 0, nsum = 0;
  for (auto i : big) {
    const Sum& a = acc[i];
    if (a.n == 0) continue;
    const double pr = a.re / a.n, pi = a.im / a.n;
    gr += pr; gi += pi;
    loc += std::sqrt(pr * pr + pi * pi);
    nsum += a.n;
    ++b.counted;
  }
  if (b.counted == 0) {
    b.global = b.local = b.mean_neighbours = kNaN;
    return b;
  }
  const double c = double(b.counted);
  b.global = std::sqrt(gr * gr + gi * gi) / c;
  b.local = loc / c;
  b.mean_neighbours = nsum / c;
  return b;
}

}  // namespace trayseg
