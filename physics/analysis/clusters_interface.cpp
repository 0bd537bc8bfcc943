// Like-species clusters and their shape; the interface of a layered state,
// its Fourier modes and their growth rates (analysis.hpp).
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

}  // namespace trayseg
