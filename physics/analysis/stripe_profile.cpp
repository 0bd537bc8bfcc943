// The coarse-grained segregation order parameter and the real-space stripe
// profile with its bands (analysis.hpp).
#include "physics/analysis/analysis.hpp"

#include "physics/analysis/pair_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace trayseg {

using namespace analysis_detail;

namespace {

// x wrapped into [0, L).
double wrap(double x, double L) {
  double w = std::fmod(x, L);
  if (w < 0) w += L;
  return w >= L ? 0.0 : w;
}

int cell_count(double length, double target) {
  return std::max(1, int(std::lround(length / target)));
}

}  // namespace

CoarseSegregation coarse_segregation(const DiscState& d, double Lx, double Ly,
                                     const CoarseSegregationOptions& o) {
  if (!(o.cell > 0)) throw std::invalid_argument("coarse_segregation: cell must be > 0");
  CoarseSegregation c;
  const double Db = [&] {
    const auto big = species_indices(d, 0);
    return big.empty() ? 1.0 : mean_diameter(d, big);
  }();
  c.nx = cell_count(Lx, o.cell * Db);
  c.ny = cell_count(Ly, o.cell * Db);
  c.cell_x = Lx / c.nx;
  c.cell_y = Ly / c.ny;
  std::vector<double> n(std::size_t(c.nx) * std::size_t(c.ny), 0.0), b(n.size(), 0.0);
  double N = 0, Nb = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const int cx = std::min(c.nx - 1, int(wrap(d.x[i], Lx) / c.cell_x));
    const int cy = std::min(c.ny - 1, std::max(0, int(std::floor(d.y[i] / c.cell_y))));
    const std::size_t k = std::size_t(cy) * std::size_t(c.nx) + std::size_t(cx);
    n[k] += 1;
    N += 1;
    if (d.species[i] == 0) { b[k] += 1; Nb += 1; }
  }
  const double x = N > 0 ? Nb / N : kNaN;
  double V = 0, r = 0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    if (n[k] == 0) continue;
    ++c.occupied;
    const double dev = b[k] - n[k] * x;
    V += dev * dev / n[k];
    if (N > 1) r += (N - n[k]) / (N - 1);
  }
  c.variance_segregated = x * (1 - x);
  c.variance = N > 0 ? V / N : kNaN;
  c.variance_random = N > 0 ? c.variance_segregated * r / N : kNaN;
  const double span = c.variance_segregated - c.variance_random;
  c.order = (Nb == 0 || Nb == N || !(span > 1e-12 * c.variance_segregated))
                ? kNaN
                : (c.variance - c.variance_random) / span;
  return c;
}

namespace {

// One band on the ring of bins while merging.
struct RingBand {
  double start = 0, width = 0;  // left edge (unwrapped, cm), width (cm)
  bool big = false;
  double peak = 0, peak_error = 0;
};

// The smoothed profile of the docs (x, fraction, error, mean, bin_width).
void smoothed_profile(const DiscState& d, double Lx, const StripeProfileOptions& o, StripeProfile& p) {
  const int n = std::max(1, int(std::lround(Lx / o.bin_width)));
  const double w = Lx / n;
  p.bin_width = w;
  std::vector<double> cnt(std::size_t(n), 0.0), big(std::size_t(n), 0.0);
  double N = 0, Nb = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const int j = std::min(n - 1, int(wrap(d.x[i], Lx) / w));
    cnt[std::size_t(j)] += 1;
    N += 1;
    if (d.species[i] == 0) { big[std::size_t(j)] += 1; Nb += 1; }
  }
  p.mean = N > 0 ? Nb / N : kNaN;
  const int K = int(std::ceil(4 * o.smoothing / w));
  std::vector<double> kern(std::size_t(2 * K + 1));
  for (int k = -K; k <= K; ++k) kern[std::size_t(k + K)] = std::exp(-0.5 * std::pow(k * w / o.smoothing, 2));
  const double binom = p.mean * (1 - p.mean);
  p.x.resize(std::size_t(n));
  p.fraction.resize(std::size_t(n));
  p.error.resize(std::size_t(n));
  for (int j = 0; j < n; ++j) {
    double T = 0, F = 0, S2 = 0;
    for (int k = -K; k <= K; ++k) {
      const std::size_t m = std::size_t(((j + k) % n + n) % n);
      const double kk = kern[std::size_t(k + K)];
      T += kk * cnt[m];
      F += kk * big[m];
      S2 += kk * kk * cnt[m];
    }
    p.x[std::size_t(j)] = (j + 0.5) * w;
    p.fraction[std::size_t(j)] = T > 0 ? F / T : p.mean;
    p.error[std::size_t(j)] = T > 0 ? std::sqrt(binom * S2) / T : std::numeric_limits<double>::infinity();
  }
}

// The runs of one sign around the ring, edges interpolated; empty when the
// profile never crosses the mean.
std::vector<RingBand> raw_bands(const StripeProfile& p, double Lx) {
  const std::size_t n = p.fraction.size();
  std::vector<double> dev(n);
  for (std::size_t j = 0; j < n; ++j) dev[j] = p.fraction[j] - p.mean;
  auto is_big = [&](std::size_t j) { return dev[j] > 0; };
  std::vector<std::size_t> first;  // first bin of each run
  for (std::size_t j = 0; j < n; ++j)
    if (is_big(j) != is_big((j + n - 1) % n)) first.push_back(j);
  std::vector<RingBand> bands;
  if (first.empty()) return bands;
  // Edge before bin j: between the centres of j - 1 and j, where dev crosses 0.
  auto edge = [&](std::size_t j) {
    const std::size_t i = (j + n - 1) % n;
    const double t = dev[i] / (dev[i] - dev[j]);  // in [0, 1): dev changes sign
    return p.x[j] - p.bin_width * (1 - t);
  };
  for (std::size_t r = 0; r < first.size(); ++r) {
    RingBand b;
    b.start = edge(first[r]);
    const std::size_t next = first[(r + 1) % first.size()];
    double end = edge(next);
    if (end <= b.start) end += Lx;
    b.width = end - b.start;
    b.big = is_big(first[r]);
    for (std::size_t j = first[r]; j != next; j = (j + 1) % n) {  // two runs at least: next != first[r]
      const double a = std::fabs(dev[j]);
      b.peak = std::max(b.peak, a);
      if (std::isfinite(p.error[j])) b.peak_error = std::max(b.peak_error, a / p.error[j]);
    }
    bands.push_back(b);
  }
  return bands;
}

// Merges the weakest band into its neighbours until none is weak (docs).
void merge_weak(std::vector<RingBand>& bands, const StripeProfileOptions& o) {
  auto score = [&](const RingBand& b) {
    const double sw = o.min_band_width > 0 ? b.width / o.min_band_width : std::numeric_limits<double>::infinity();
    const double sp = o.significance > 0 ? b.peak_error / o.significance : std::numeric_limits<double>::infinity();
    return std::min(sw, sp);
  };
  while (bands.size() >= 2) {
    std::size_t weakest = bands.size();
    double low = 1.0;
    for (std::size_t k = 0; k < bands.size(); ++k) {
      const double s = score(bands[k]);
      if (s < low) { low = s; weakest = k; }
    }
    if (weakest == bands.size()) return;
    if (bands.size() == 2) { bands.clear(); return; }
    const std::size_t n = bands.size();
    const std::size_t left = (weakest + n - 1) % n, right = (weakest + 1) % n;
    RingBand& L = bands[left];
    L.width += bands[weakest].width + bands[right].width;
    L.peak = std::max(L.peak, bands[right].peak);
    L.peak_error = std::max(L.peak_error, bands[right].peak_error);
    // Erase `weakest` and `right` (right may be index 0 when weakest is last).
    const std::size_t hi = std::max(weakest, right), lo = std::min(weakest, right);
    bands.erase(bands.begin() + std::ptrdiff_t(hi));
    bands.erase(bands.begin() + std::ptrdiff_t(lo));
  }
}

}  // namespace

StripeProfile stripe_profile(const DiscState& d, double Lx, const StripeProfileOptions& o) {
  if (!(Lx > 0)) throw std::invalid_argument("stripe_profile: Lx must be > 0");
  if (!(o.bin_width > 0) || !(o.smoothing > 0))
    throw std::invalid_argument("stripe_profile: bin_width and smoothing must be > 0");
  if (!(o.min_band_width >= 0) || !(o.significance >= 0))
    throw std::invalid_argument("stripe_profile: min_band_width and significance must be >= 0");
  StripeProfile p;
  smoothed_profile(d, Lx, o, p);
  p.big_mean = p.big_min = p.big_max = p.small_mean = p.small_min = p.small_max = kNaN;
  if (d.size() == 0) return p;
  std::vector<RingBand> ring = raw_bands(p, Lx);
  merge_weak(ring, o);
  for (const RingBand& r : ring)
    p.bands.push_back({wrap(r.start, Lx), r.width, r.big, r.peak, r.peak_error});
  std::sort(p.bands.begin(), p.bands.end(), [](const Band& a, const Band& b) { return a.start < b.start; });
  double sb = 0, ss = 0;
  int nb = 0, ns = 0;
  for (const Band& b : p.bands) {
    double& mn = b.big ? p.big_min : p.small_min;
    double& mx = b.big ? p.big_max : p.small_max;
    mn = std::isnan(mn) ? b.width : std::min(mn, b.width);
    mx = std::isnan(mx) ? b.width : std::max(mx, b.width);
    (b.big ? sb : ss) += b.width;
    ++(b.big ? nb : ns);
  }
  p.count = nb;
  if (nb) p.big_mean = sb / nb;
  if (ns) p.small_mean = ss / ns;
  return p;
}

}  // namespace trayseg
