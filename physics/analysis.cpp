#include "analysis.hpp"

#include "noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace trayseg {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Pairs (i < j) closer than factor (D_i + D_j) / 2, found on a cell grid
// (cells at least as wide as the largest cut-off; periodic in x).
std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs(const DiscState& d,
                                                                     double Lx, double Ly,
                                                                     double factor) {
  const std::size_t n = d.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (n < 2) return pairs;
  const double dmax = *std::max_element(d.diameter.begin(), d.diameter.end());
  const double cut = factor * dmax;
  auto close = [&](std::size_t i, std::size_t j) {
    const double dx = minimum_image(d.x[i] - d.x[j], Lx), dy = d.y[i] - d.y[j];
    const double c = factor * 0.5 * (d.diameter[i] + d.diameter[j]);
    return dx * dx + dy * dy < c * c;
  };
  const int nx = std::max(1, int(std::floor(Lx / cut)));
  const int ny = std::max(1, int(std::floor(Ly / cut)));
  if (nx < 3) {  // too few cells for the periodic stencil: every pair
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (close(i, j)) pairs.emplace_back(std::uint32_t(i), std::uint32_t(j));
    return pairs;
  }
  auto cell_x = [&](double x) {
    double w = std::fmod(x, Lx);
    if (w < 0) w += Lx;
    return std::min(nx - 1, std::max(0, int(w / Lx * nx)));
  };
  auto cell_y = [&](double y) { return std::min(ny - 1, std::max(0, int(y / Ly * ny))); };
  // Counting sort of the discs into cells.
  std::vector<int> cell(n);
  std::vector<std::size_t> start(std::size_t(nx) * ny + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell[i] = cell_y(d.y[i]) * nx + cell_x(d.x[i]);
    ++start[std::size_t(cell[i]) + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[std::size_t(cell[i])]++] = std::uint32_t(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell[i] % nx, cy = cell[i] / nx;
    for (int oy = -1; oy <= 1; ++oy) {
      const int yy = cy + oy;
      if (yy < 0 || yy >= ny) continue;
      for (int ox = -1; ox <= 1; ++ox) {
        const int xx = (cx + ox + nx) % nx;
        const std::size_t c = std::size_t(yy) * nx + xx;
        for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
          const std::size_t j = order[k];
          if (j > i && close(i, j)) pairs.emplace_back(std::uint32_t(i), std::uint32_t(j));
        }
      }
    }
  }
  return pairs;
}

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

double minimum_image(double dx, double Lx) {
  dx -= Lx * std::nearbyint(dx / Lx);
  return dx;
}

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

}  // namespace trayseg
