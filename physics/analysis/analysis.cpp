#include "physics/analysis/analysis.hpp"

#include "physics/model/noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace trayseg {

namespace {

// Visits every pair (i, j) of the discs listed in `idx` (i before j in idx
// order of the cell scan, each unordered pair once) with centre distance <
// cut, as f(i, j, dx, dy, r2) with dx = minimum_image(x_i - x_j), dy = y_i -
// y_j. Cell grid at least `cut` wide, periodic in x; y clamped to the walls.
// Fewer than 3 cells across x: every pair.
template <class F>
void for_each_close_pair(const DiscState& d, const std::vector<std::uint32_t>& idx, double Lx,
                         double Ly, double cut, F&& f) {
  const std::size_t n = idx.size();
  if (n < 2 || !(cut > 0)) return;
  const double cut2 = cut * cut;
  auto visit = [&](std::uint32_t i, std::uint32_t j) {
    const double dx = minimum_image(d.x[i] - d.x[j], Lx), dy = d.y[i] - d.y[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 < cut2) f(i, j, dx, dy, r2);
  };
  const int nx = std::max(1, int(std::floor(Lx / cut)));
  const int ny = std::max(1, int(std::floor(Ly / cut)));
  if (nx < 3) {
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) visit(idx[a], idx[b]);
    return;
  }
  auto cell_x = [&](double x) {
    double w = std::fmod(x, Lx);
    if (w < 0) w += Lx;
    return std::min(nx - 1, std::max(0, int(w / Lx * nx)));
  };
  auto cell_y = [&](double y) { return std::min(ny - 1, std::max(0, int(y / Ly * ny))); };
  // Counting sort of the listed discs into cells; `pos` = rank in idx.
  std::vector<int> cell(n);
  std::vector<std::size_t> start(std::size_t(nx) * ny + 1, 0);
  for (std::size_t a = 0; a < n; ++a) {
    cell[a] = cell_y(d.y[idx[a]]) * nx + cell_x(d.x[idx[a]]);
    ++start[std::size_t(cell[a]) + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t a = 0; a < n; ++a) order[fill[std::size_t(cell[a])]++] = std::uint32_t(a);
  }
  for (std::size_t a = 0; a < n; ++a) {
    const int cx = cell[a] % nx, cy = cell[a] / nx;
    for (int oy = -1; oy <= 1; ++oy) {
      const int yy = cy + oy;
      if (yy < 0 || yy >= ny) continue;
      for (int ox = -1; ox <= 1; ++ox) {
        const int xx = (cx + ox + nx) % nx;
        const std::size_t c = std::size_t(yy) * nx + xx;
        for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
          const std::size_t b = order[k];
          if (b > a) visit(idx[a], idx[b]);
        }
      }
    }
  }
}

std::vector<std::uint32_t> all_indices(const DiscState& d) {
  std::vector<std::uint32_t> idx(d.size());
  std::iota(idx.begin(), idx.end(), 0u);
  return idx;
}

std::vector<std::uint32_t> species_indices(const DiscState& d, int species) {
  std::vector<std::uint32_t> idx;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.species[i] == species) idx.push_back(std::uint32_t(i));
  return idx;
}

// Pairs (i < j) of the listed discs closer than factor (D_i + D_j) / 2.
std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs(
    const DiscState& d, const std::vector<std::uint32_t>& idx, double Lx, double Ly, double factor) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (idx.size() < 2) return pairs;
  double dmax = 0;
  for (auto i : idx) dmax = std::max(dmax, d.diameter[i]);
  for_each_close_pair(d, idx, Lx, Ly, factor * dmax,
                      [&](std::uint32_t i, std::uint32_t j, double, double, double r2) {
                        const double c = factor * 0.5 * (d.diameter[i] + d.diameter[j]);
                        if (r2 < c * c) pairs.emplace_back(std::min(i, j), std::max(i, j));
                      });
  return pairs;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs(const DiscState& d,
                                                                     double Lx, double Ly,
                                                                     double factor) {
  return neighbour_pairs(d, all_indices(d), Lx, Ly, factor);
}

double mean_diameter(const DiscState& d, const std::vector<std::uint32_t>& idx) {
  double s = 0;
  for (auto i : idx) s += d.diameter[i];
  return idx.empty() ? 0.0 : s / double(idx.size());
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// like() of the docs for one labelling.
double like_fraction(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                     const std::vector<std::uint8_t>& label, const std::vector<std::uint32_t>& degree,
                     std::vector<std::uint32_t>& big_nb, std::size_t* counted) {
  std::fill(big_nb.begin(), big_nb.end(), 0u);
  for (const auto& [i, j] : pairs) {
    if (label[j] == 0) ++big_nb[i];
    if (label[i] == 0) ++big_nb[j];
  }
  double sum = 0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] != 0 || degree[i] == 0) continue;
    sum += double(big_nb[i]) / double(degree[i]);
    ++c;
  }
  if (counted) *counted = c;
  return c ? sum / double(c) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Segregation segregation_order(const DiscState& d, double Lx, double Ly,
                              const SegregationOptions& o) {
  if (o.shuffles < 1) throw std::invalid_argument("segregation_order: shuffles must be >= 1");
  if (!(o.neighbour_factor > 0))
    throw std::invalid_argument("segregation_order: neighbour_factor must be > 0");
  const std::size_t n = d.size();
  Segregation s;
  const auto pairs = neighbour_pairs(d, Lx, Ly, o.neighbour_factor);
  std::vector<std::uint32_t> degree(n, 0), big_nb(n, 0);
  for (const auto& [i, j] : pairs) { ++degree[i]; ++degree[j]; }
  s.like = like_fraction(pairs, d.species, degree, big_nb, &s.big_counted);
  // Baseline: the labels permuted (Fisher-Yates, counter-based draws).
  const CounterRng rng(o.seed);
  double base = 0;
  std::vector<std::uint8_t> label(n);
  for (int k = 0; k < o.shuffles; ++k) {
    label = d.species;
    for (std::size_t i = n; i-- > 1;) {
      const double u = rng.uniform01(std::uint64_t(k), std::uint32_t(i), NoiseStream::Shuffle).x;
      const std::size_t j = std::min(i, std::size_t(u * double(i + 1)));  // u in (0, 1]
      std::swap(label[i], label[j]);
    }
    base += like_fraction(pairs, label, degree, big_nb, nullptr);
  }
  s.like_shuffled = base / double(o.shuffles);
  const double denom = 1.0 - s.like_shuffled;
  s.order = (s.big_counted == 0 || !(denom > 0)) ? std::numeric_limits<double>::quiet_NaN()
                                                 : (s.like - s.like_shuffled) / denom;
  return s;
}

StructureFactor big_structure_factor(const DiscState& d, double Lx, double Ly, int mx_max,
                                     int my_max) {
  StructureFactor f;
  double dsum = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.species[i] == 0) { ++f.count; dsum += d.diameter[i]; }
  const double Db = f.count ? dsum / double(f.count) : 1.0;
  if (mx_max <= 0) mx_max = std::max(1, int(std::floor(Lx / (2 * Db))));
  if (my_max <= 0) my_max = std::max(1, int(std::floor(Ly / Db)));
  f.Sx.assign(std::size_t(mx_max), 0.0);
  f.Sy.assign(std::size_t(my_max), 0.0);
  if (f.count == 0) return f;
  const double N = double(f.count);
  for (int m = 1; m <= mx_max; ++m) {
    const double k = 2 * kPi * m / Lx;
    double c = 0, s = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d.species[i] != 0) continue;
      c += std::cos(k * d.x[i]);
      s += std::sin(k * d.x[i]);
    }
    f.Sx[std::size_t(m - 1)] = (c * c + s * s) / N;
  }
  for (int m = 1; m <= my_max; ++m) {
    double c = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d.species[i] != 0) continue;
      const double band = Ly - d.diameter[i];
      double u = band > 0 ? (d.y[i] - 0.5 * d.diameter[i]) / band : 0.5;
      u = std::min(1.0, std::max(0.0, u));
      c += std::cos(kPi * m * u);
    }
    f.Sy[std::size_t(m - 1)] = 2 * c * c / N;
  }
  const auto px = std::max_element(f.Sx.begin(), f.Sx.end());
  f.m_star = int(px - f.Sx.begin()) + 1;
  f.Sx_peak = *px;
  f.wavelength = Lx / f.m_star;
  const auto py = std::max_element(f.Sy.begin(), f.Sy.end());
  f.my_star = int(py - f.Sy.begin()) + 1;
  f.Sy_peak = *py;
  return f;
}

PositionDifference position_difference(const DiscState& a, const DiscState& b, double Lx) {
  if (a.size() != b.size())
    throw std::invalid_argument("position_difference: states of " + std::to_string(a.size()) +
                                " and " + std::to_string(b.size()) + " discs");
  PositionDifference p;
  if (a.size() == 0) return p;
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double dx = minimum_image(a.x[i] - b.x[i], Lx), dy = a.y[i] - b.y[i];
    const double r = std::sqrt(dx * dx + dy * dy);
    sum += r;
    p.max = std::max(p.max, r);
  }
  p.mean = sum / double(a.size());
  return p;
}

// ---------------------------------------------------------------------------
// Stripes

const char* to_string(StripeOrientation o) {
  switch (o) {
    case StripeOrientation::Perpendicular: return "perpendicular";
    case StripeOrientation::Parallel: return "parallel";
    default: return "none";
  }
}

StripePattern stripe_pattern(const StructureFactor& f, double Lx, const StripeOptions& o) {
  StripePattern p;
  p.m_star = f.m_star;
  p.wavelength = f.m_star > 0 ? Lx / f.m_star : 0.0;
  p.Sx_peak = f.Sx_peak;
  p.Sy_peak = f.Sy_peak;
  p.my_star = f.my_star;
  p.threshold = std::max(o.significance, o.significance_fraction * double(f.count));
  if (f.count == 0) return p;
  if (f.Sx_peak >= p.threshold && f.Sx_peak > f.Sy_peak)
    p.orientation = StripeOrientation::Perpendicular;
  else if (f.Sy_peak >= p.threshold && f.Sy_peak > f.Sx_peak)
    p.orientation = StripeOrientation::Parallel;
  return p;
}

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

// ---------------------------------------------------------------------------
// Stroboscopic MSD

StroboscopicMSD::StroboscopicMSD(double Lx) : Lx_(Lx) {
  if (!(Lx > 0)) throw std::invalid_argument("StroboscopicMSD: Lx must be > 0");
}

void StroboscopicMSD::add(const DiscState& s) {
  const std::size_t n = s.size();
  if (samples_ == 0) {
    x0_ = s.x; y0_ = s.y; xu_ = s.x; yu_ = s.y; xlast_ = s.x;
    species_ = s.species;
    fixed_ = s.fixed;
  } else {
    if (n != x0_.size())
      throw std::invalid_argument("StroboscopicMSD::add: " + std::to_string(n) + " discs, the first sample had " +
                                  std::to_string(x0_.size()));
    for (std::size_t i = 0; i < n; ++i) {
      xu_[i] += minimum_image(s.x[i] - xlast_[i], Lx_);
      yu_[i] = s.y[i];
      xlast_[i] = s.x[i];
    }
  }
  ++samples_;
}

MSDValue StroboscopicMSD::value() const {
  double sum[3] = {0, 0, 0};
  std::size_t cnt[3] = {0, 0, 0};
  for (std::size_t i = 0; i < x0_.size(); ++i) {
    if (fixed_[i]) continue;
    const double dx = xu_[i] - x0_[i], dy = yu_[i] - y0_[i];
    const double r2 = dx * dx + dy * dy;
    sum[0] += r2; ++cnt[0];
    const int sp = species_[i] == 0 ? 1 : 2;
    sum[sp] += r2; ++cnt[sp];
  }
  auto mean = [&](int k) { return cnt[k] ? sum[k] / double(cnt[k]) : kNaN; };
  return MSDValue{mean(0), mean(1), mean(2)};
}

// ---------------------------------------------------------------------------
// Clusters

ClusterStats like_species_clusters(const DiscState& d, double Lx, double Ly, const ClusterOptions& o) {
  if (!(o.contact_factor > 0))
    throw std::invalid_argument("like_species_clusters: contact_factor must be > 0");
  ClusterStats st;
  const auto idx = species_indices(d, o.species);
  const auto pairs = neighbour_pairs(d, idx, Lx, Ly, o.contact_factor);
  // Adjacency (CSR) over all disc indices.
  const std::size_t n = d.size();
  std::vector<std::uint32_t> off(n + 1, 0), adj(2 * pairs.size());
  for (const auto& [i, j] : pairs) { ++off[i + 1]; ++off[j + 1]; }
  std::partial_sum(off.begin(), off.end(), off.begin());
  {
    std::vector<std::uint32_t> fill(off.begin(), off.end() - 1);
    for (const auto& [i, j] : pairs) { adj[fill[i]++] = j; adj[fill[j]++] = i; }
  }
  std::vector<char> seen(n, 0);
  std::vector<double> xu(n, 0.0);
  std::vector<std::uint32_t> members, queue;
  for (auto root : idx) {
    if (seen[root]) continue;
    // Breadth-first spanning tree; x unwrapped along its edges.
    members.clear();
    queue.assign(1, root);
    seen[root] = 1;
    xu[root] = d.x[root];
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t i = queue[q];
      members.push_back(i);
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::uint32_t j = adj[k];
        if (seen[j]) continue;
        seen[j] = 1;
        xu[j] = xu[i] + minimum_image(d.x[j] - d.x[i], Lx);
        queue.push_back(j);
      }
    }
    if (members.size() < o.min_size) continue;
    ClusterShape c;
    c.size = members.size();
    // Closure: every contact must agree with the unwrapped positions.
    for (auto i : members)
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::uint32_t j = adj[k];
        if (std::fabs((xu[j] - xu[i]) - minimum_image(d.x[j] - d.x[i], Lx)) > 0.5 * Lx) c.wraps = true;
      }
    double sx = 0, sy = 0;
    for (auto i : members) { sx += xu[i]; sy += d.y[i]; }
    const double nn = double(c.size);
    const double mx = sx / nn, my = sy / nn;
    double gxx = 0, gyy = 0, gxy = 0;
    for (auto i : members) {
      const double dx = xu[i] - mx, dy = d.y[i] - my, self = d.diameter[i] * d.diameter[i] / 16.0;
      gxx += dx * dx + self;
      gyy += dy * dy + self;
      gxy += dx * dy;
    }
    c.gxx = gxx / nn; c.gyy = gyy / nn; c.gxy = gxy / nn;
    double cx = std::fmod(mx, Lx);
    if (cx < 0) cx += Lx;
    c.cx = cx;
    c.cy = my;
    const double tr = 0.5 * (c.gxx + c.gyy), det = std::hypot(0.5 * (c.gxx - c.gyy), c.gxy);
    c.l1 = tr + det;
    c.l2 = tr - det;
    c.elongation = c.l2 > 0 ? std::sqrt(c.l1 / c.l2) : std::numeric_limits<double>::infinity();
    double ang = 0.5 * std::atan2(2 * c.gxy, c.gxx - c.gyy) * 180.0 / kPi;  // (-90, 90]
    if (ang <= -90.0) ang += 180.0;
    c.angle = ang;
    st.clusters.push_back(c);
  }
  std::stable_sort(st.clusters.begin(), st.clusters.end(),
                   [](const ClusterShape& a, const ClusterShape& b) { return a.size > b.size; });
  double w = 0, el = 0, c2 = 0, gx = 0, gy = 0;
  for (const auto& c : st.clusters) {
    st.discs_in_kept += c.size;
    if (c.wraps) { ++st.wrapping; continue; }
    ++st.shaped;
    const double n = double(c.size);
    w += n;
    el += n * c.elongation;
    c2 += n * std::cos(2 * c.angle * kPi / 180.0);
    gx += n * c.gxx;
    gy += n * c.gyy;
  }
  if (st.shaped == 0) {
    st.mean_elongation = st.cos2theta = st.anisotropy_x = kNaN;
  } else {
    st.mean_elongation = el / w;
    st.cos2theta = c2 / w;
    st.anisotropy_x = gx / gy;
  }
  return st;
}

// ---------------------------------------------------------------------------
// Interface

Interface layer_interface(const DiscState& d, double Lx, double Ly, const InterfaceOptions& o) {
  (void)Ly;
  if (!(o.bin_width > 0)) throw std::invalid_argument("layer_interface: bin_width must be > 0");
  Interface f;
  const int nb = std::max(1, int(std::lround(Lx / o.bin_width)));
  const double w = Lx / nb;
  f.x.resize(std::size_t(nb));
  for (int b = 0; b < nb; ++b) f.x[std::size_t(b)] = (b + 0.5) * w;
  f.h.assign(std::size_t(nb), kNaN);
  // Which species lies below.
  double sy[2] = {0, 0};
  std::size_t ny[2] = {0, 0};
  for (std::size_t i = 0; i < d.size(); ++i) { sy[d.species[i] ? 1 : 0] += d.y[i]; ++ny[d.species[i] ? 1 : 0]; }
  f.big_below = !(ny[0] && ny[1]) || sy[0] / double(ny[0]) <= sy[1] / double(ny[1]);
  const int lower = f.big_below ? 0 : 1;
  // Discs per bin as (y, is_lower), sorted by y.
  std::vector<std::vector<std::pair<double, int>>> bins(static_cast<std::size_t>(nb));
  for (std::size_t i = 0; i < d.size(); ++i) {
    double xw = std::fmod(d.x[i], Lx);
    if (xw < 0) xw += Lx;
    const int b = std::min(nb - 1, std::max(0, int(xw / w)));
    bins[std::size_t(b)].emplace_back(d.y[i], (d.species[i] ? 1 : 0) == lower ? 1 : 0);
  }
  for (int b = 0; b < nb; ++b) {
    auto& v = bins[std::size_t(b)];
    std::sort(v.begin(), v.end());
    int nl = 0;
    for (const auto& e : v) nl += e.second;
    const int nu = int(v.size()) - nl;
    if (nl == 0 || nu == 0) continue;
    // Cost below every disc: all lower-species discs lie above h.
    int cost = nl, best = nl;
    std::vector<std::size_t> gaps;  // gap g lies between v[g-1] and v[g]; g = 0 below all
    gaps.push_back(0);
    for (std::size_t k = 0; k < v.size(); ++k) {
      cost += v[k].second ? -1 : +1;
      if (cost < best) { best = cost; gaps.assign(1, k + 1); }
      else if (cost == best) gaps.push_back(k + 1);
    }
    double sum = 0;
    for (auto g : gaps) {
      const double lo = g == 0 ? v.front().first : v[g - 1].first;
      const double hi = g == v.size() ? v.back().first : v[g].first;
      sum += 0.5 * (lo + hi);
    }
    f.h[std::size_t(b)] = sum / double(gaps.size());
  }
  // Statistics over valid bins; invalid bins interpolated for the transform.
  std::vector<int> valid;
  for (int b = 0; b < nb; ++b)
    if (std::isfinite(f.h[std::size_t(b)])) valid.push_back(b);
  f.invalid = std::size_t(nb) - valid.size();
  const int m_max = o.m_max > 0 ? o.m_max : std::max(1, nb / 4);
  if (valid.empty()) {
    f.mean = f.width = kNaN;
    f.amplitude.assign(std::size_t(m_max), kNaN);
    f.strongest_amplitude = kNaN;
    return f;
  }
  double s = 0;
  for (int b : valid) s += f.h[std::size_t(b)];
  f.mean = s / double(valid.size());
  double v2 = 0;
  for (int b : valid) v2 += (f.h[std::size_t(b)] - f.mean) * (f.h[std::size_t(b)] - f.mean);
  f.width = std::sqrt(v2 / double(valid.size()));
  std::vector<double> hf(static_cast<std::size_t>(nb));
  for (std::size_t k = 0; k < valid.size(); ++k) {
    const int b0 = valid[k], b1 = valid[(k + 1) % valid.size()];
    const int span = k + 1 < valid.size() ? b1 - b0 : b1 + nb - b0;  // nb when only one valid bin
    const double h0 = f.h[std::size_t(b0)], h1 = f.h[std::size_t(b1)];
    for (int j = 0; j < std::max(span, 1); ++j)
      hf[std::size_t((b0 + j) % nb)] = span > 0 ? h0 + (h1 - h0) * double(j) / double(span) : h0;
  }
  f.amplitude.assign(std::size_t(m_max), 0.0);
  for (int m = 1; m <= m_max; ++m) {
    double c = 0, si = 0;
    for (int b = 0; b < nb; ++b) {
      const double ph = 2 * kPi * m * f.x[std::size_t(b)] / Lx, u = hf[std::size_t(b)] - f.mean;
      c += u * std::cos(ph);
      si += u * std::sin(ph);
    }
    f.amplitude[std::size_t(m - 1)] = 2.0 / nb * std::sqrt(c * c + si * si);
  }
  const auto pk = std::max_element(f.amplitude.begin(), f.amplitude.end());
  f.m_strongest = int(pk - f.amplitude.begin()) + 1;
  f.strongest_amplitude = *pk;
  return f;
}

GrowthFit fit_growth_rate(const std::vector<double>& t, const std::vector<double>& a, double t0,
                          double t1) {
  if (t.size() != a.size()) throw std::invalid_argument("fit_growth_rate: t and a differ in length");
  GrowthFit g;
  std::vector<double> ts, ls;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] <= t1 && a[k] > 0 && std::isfinite(a[k])) {
      ts.push_back(t[k]);
      ls.push_back(std::log(a[k]));
    }
  g.points = ts.size();
  if (ts.size() < 2) {
    g.rate = g.rate_error = g.amplitude_start = g.amplitude_end = kNaN;
    return g;
  }
  const double n = double(ts.size());
  double mt = 0, ml = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) { mt += ts[k]; ml += ls[k]; }
  mt /= n; ml /= n;
  double stt = 0, stl = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    stt += (ts[k] - mt) * (ts[k] - mt);
    stl += (ts[k] - mt) * (ls[k] - ml);
  }
  if (!(stt > 0)) {
    g.rate = g.rate_error = g.amplitude_start = g.amplitude_end = kNaN;
    return g;
  }
  g.rate = stl / stt;
  const double icpt = ml - g.rate * mt;
  if (ts.size() >= 3) {
    double rss = 0;
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const double e = ls[k] - icpt - g.rate * ts[k];
      rss += e * e;
    }
    g.rate_error = std::sqrt(rss / (n - 2) / stt);
  } else {
    g.rate_error = kNaN;
  }
  g.amplitude_start = std::exp(icpt + g.rate * ts.front());
  g.amplitude_end = std::exp(icpt + g.rate * ts.back());
  return g;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

GrowthFit fastest_growing_mode(const std::vector<double>& t,
                               const std::vector<std::vector<double>>& spectra, double t0,
                               double t1) {
  if (t.size() != spectra.size())
    throw std::invalid_argument("fastest_growing_mode: t and spectra differ in length");
  GrowthFit best;
  best.rate = kNaN;
  std::size_t last = t.size();
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] <= t1) last = k;
  if (last == t.size()) return best;
  const std::size_t modes = spectra[last].size();
  for (const auto& s : spectra)
    if (s.size() != modes) throw std::invalid_argument("fastest_growing_mode: spectra of different lengths");
  std::vector<double> end(spectra[last]);
  std::vector<double> sorted;
  for (double v : end)
    if (std::isfinite(v)) sorted.push_back(v);
  if (sorted.empty()) return best;
  const double floor = median(std::move(sorted));
  bool any_above = false;
  for (double v : end) any_above = any_above || v >= 3 * floor;
  std::vector<double> a(t.size());
  for (std::size_t m = 0; m < modes; ++m) {
    if (any_above && !(end[m] >= 3 * floor)) continue;
    for (std::size_t k = 0; k < t.size(); ++k) a[k] = spectra[k][m];
    GrowthFit g = fit_growth_rate(t, a, t0, t1);
    if (!std::isfinite(g.rate)) continue;
    if (best.m == 0 || g.rate > best.rate) {
      best = g;
      best.m = int(m) + 1;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------
// Mean force and potential

double line_of_centres_force(double x1, double y1, double x2, double y2, double f1x, double f1y,
                             double f2x, double f2y, double Lx) {
  const double dx = minimum_image(x2 - x1, Lx), dy = y2 - y1;
  const double r = std::hypot(dx, dy);
  if (!(r > 0)) throw std::invalid_argument("line_of_centres_force: the two centres coincide");
  return 0.5 * ((f2x - f1x) * dx + (f2y - f1y) * dy) / r;
}

std::vector<double> potential_from_mean_force(const std::vector<double>& r,
                                              const std::vector<double>& F) {
  if (r.empty() || r.size() != F.size())
    throw std::invalid_argument("potential_from_mean_force: r and F must be non-empty and of equal length");
  for (std::size_t k = 1; k < r.size(); ++k)
    if (!(r[k] > r[k - 1])) throw std::invalid_argument("potential_from_mean_force: r must increase strictly");
  std::vector<double> V(r.size(), 0.0);
  for (std::size_t k = r.size() - 1; k-- > 0;)
    V[k] = V[k + 1] + 0.5 * (F[k] + F[k + 1]) * (r[k + 1] - r[k]);
  return V;
}

// ---------------------------------------------------------------------------

std::vector<std::pair<std::string, double>> live_measures(const DiscState& d, const Model& m) {
  const Segregation s = segregation_order(d, m.Lx, m.Ly);
  const StructureFactor f = big_structure_factor(d, m.Lx, m.Ly);
  const StripePattern p = stripe_pattern(f, m.Lx);
  const BondOrder b = big_bond_order(d, m.Lx, m.Ly);
  return {{"order", s.order},
          {"m_star", double(p.m_star)},
          {"stripe_wavelength", p.wavelength},
          {"Sx_peak", p.Sx_peak},
          {"Sy_peak", p.Sy_peak},
          {"stripe_orientation", double(int(p.orientation))},
          {"psi6_global", b.global},
          {"psi6_local", b.local}};
}

}  // namespace trayseg
