// Internal to physics/analysis: the pair search the measures share (a cell
// grid, periodic in x) and small helpers. Not part of the analysis API.
#pragma once

#include "physics/backend.hpp"
#include "physics/model/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace trayseg::analysis_detail {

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

inline std::vector<std::uint32_t> all_indices(const DiscState& d) {
  std::vector<std::uint32_t> idx(d.size());
  std::iota(idx.begin(), idx.end(), 0u);
  return idx;
}

inline std::vector<std::uint32_t> species_indices(const DiscState& d, int species) {
  std::vector<std::uint32_t> idx;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.species[i] == species) idx.push_back(std::uint32_t(i));
  return idx;
}

// Pairs (i < j) of the listed discs closer than factor (D_i + D_j) / 2.
inline std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs(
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

inline std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbour_pairs(const DiscState& d,
                                                                     double Lx, double Ly,
                                                                     double factor) {
  return neighbour_pairs(d, all_indices(d), Lx, Ly, factor);
}

inline double mean_diameter(const DiscState& d, const std::vector<std::uint32_t>& idx) {
  double s = 0;
  for (auto i : idx) s += d.diameter[i];
  return idx.empty() ? 0.0 : s / double(idx.size());
}

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace trayseg::analysis_detail
