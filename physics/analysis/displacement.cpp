// Displacements: the per-disc difference of two states and the
// stroboscopic mean-square displacement and its frames (analysis.hpp).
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

bool is_stroboscopic(double t, double t_ref, double frequency, double tolerance) {
  if (!(frequency > 0)) return true;
  if (!std::isfinite(t) || !std::isfinite(t_ref)) return false;
  const double p = (t - t_ref) * frequency;
  return std::fabs(p - std::nearbyint(p)) <= tolerance;
}

std::vector<std::size_t> stroboscopic_frames(const std::vector<double>& t, double frequency,
                                             double tolerance) {
  std::vector<std::size_t> k;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (is_stroboscopic(t[i], t[0], frequency, tolerance)) k.push_back(i);
  return k;
}

}  // namespace trayseg
