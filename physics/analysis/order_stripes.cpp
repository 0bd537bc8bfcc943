// The segregation order parameter, the structure factor of the big discs,
// the stripe pattern and the live measures of series.csv (analysis.hpp).
#include "physics/analysis/analysis.hpp"

#include "physics/analysis/pair_search.hpp"
#include "physics/model/noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace trayseg {

using namespace analysis_detail;

namespace {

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
  if (!(o.cutoff >= 0)) throw std::invalid_argument("segregation_order: cutoff must be >= 0");
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (o.cutoff > 0)
    for_each_close_pair(d, all_indices(d), Lx, Ly, o.cutoff,
                        [&](std::uint32_t i, std::uint32_t j, double, double, double) {
                          pairs.emplace_back(std::min(i, j), std::max(i, j));
                        });
  else
    pairs = neighbour_pairs(d, Lx, Ly, o.neighbour_factor);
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

std::vector<std::pair<std::string, double>> live_measures(const DiscState& d, const Model& m) {
  const Segregation s = segregation_order(d, m.Lx, m.Ly);
  const StructureFactor f = big_structure_factor(d, m.Lx, m.Ly);
  const StripePattern p = stripe_pattern(f, m.Lx);
  const BondOrder b = big_bond_order(d, m.Lx, m.Ly);
  const StripeProfile rs = stripe_profile(d, m.Lx);
  const CoarseSegregation cg = coarse_segregation(d, m.Lx, m.Ly);
  return {{"order", s.order},
          {"m_star", double(p.m_star)},
          {"stripe_wavelength", p.wavelength},
          {"Sx_peak", p.Sx_peak},
          {"Sy_peak", p.Sy_peak},
          {"stripe_orientation", double(int(p.orientation))},
          {"psi6_global", b.global},
          {"psi6_local", b.local},
          {"stripe_count_rs", double(rs.count)},
          {"big_band_mean", rs.big_mean},
          {"order_cg", cg.order}};
}

}  // namespace trayseg
