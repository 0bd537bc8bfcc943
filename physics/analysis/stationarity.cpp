// Stationarity of a run from its frames' stripe counts and order (analysis.hpp).
#include "physics/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

namespace trayseg {

namespace {

void check(const std::vector<double>& t, const std::vector<int>& count,
           const std::vector<double>& order, const StationarityOptions& o) {
  if (count.size() != t.size() || order.size() != t.size())
    throw std::invalid_argument("stationarity: " + std::to_string(t.size()) + " times, " +
                                std::to_string(count.size()) + " counts and " +
                                std::to_string(order.size()) + " order values: one per frame");
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1]))
      throw std::invalid_argument("stationarity: the frame times must increase (frame " +
                                  std::to_string(k) + ")");
  if (!(o.window > 0) || !std::isfinite(o.window))
    throw std::invalid_argument("stationarity: window must be a positive time (s)");
  if (!(o.agreement > 0 && o.agreement <= 1))
    throw std::invalid_argument("stationarity: agreement must lie in (0, 1]");
  if (!(o.order_drift >= 0))
    throw std::invalid_argument("stationarity: order_drift must be >= 0");
}

// The stretch of frames [first, t.size()): its most frequent count (the
// smaller on a tie), that count's share, and the change of the mean order
// between the halves split at the stretch's middle time.
Stationarity stretch(const std::vector<double>& t, const std::vector<int>& count,
                     const std::vector<double>& order, std::size_t first) {
  Stationarity s;
  std::map<int, std::size_t> tally;
  for (std::size_t k = first; k < t.size(); ++k) ++tally[count[k]];
  std::size_t best = 0;
  for (const auto& [n, c] : tally)
    if (c > best) best = c, s.count = n;
  const std::size_t frames = t.size() - first;
  s.share = double(best) / double(frames);
  const double middle = 0.5 * (t[first] + t.back());
  double sum[2] = {0, 0};
  std::size_t n[2] = {0, 0};
  for (std::size_t k = first; k < t.size(); ++k) {
    const int h = t[k] < middle ? 0 : 1;
    sum[h] += order[k];
    ++n[h];
  }
  s.order_mean = (sum[0] + sum[1]) / double(frames);
  s.order_change = (n[0] && n[1]) ? sum[1] / double(n[1]) - sum[0] / double(n[0]) : 0.0;
  return s;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string percent(double share) { return std::to_string(int(std::lround(100 * share))) + "%"; }

}  // namespace

Stationarity stationarity(const std::vector<double>& t, const std::vector<int>& count,
                          const std::vector<double>& order, const StationarityOptions& o) {
  check(t, count, order, o);
  Stationarity last;
  if (t.empty() || t.back() - t.front() < o.window) {
    last.reason = "the frames span " + number(t.empty() ? 0.0 : t.back() - t.front()) +
                  " s, less than the window of " + number(o.window) + " s";
    return last;
  }
  // The last frame that starts a full window; stretches start at or before it.
  std::size_t latest = 0;
  while (latest + 1 < t.size() && t.back() - t[latest + 1] >= o.window) ++latest;
  for (std::size_t k = 0; k <= latest; ++k) {
    Stationarity s = stretch(t, count, order, k);
    if (count[k] == s.count && s.share >= o.agreement &&
        std::abs(s.order_change) <= o.order_drift) {
      s.stationary = true;
      s.since = t[k];
      return s;
    }
  }
  last = stretch(t, count, order, latest);
  if (last.share < o.agreement)
    last.reason = "the stripe count changes: the last " + number(t.back() - t[latest]) +
                  " s hold their most frequent count " + std::to_string(last.count) + " in " +
                  percent(last.share) + " of the frames (at least " + percent(o.agreement) +
                  " needed)";
  else if (std::abs(last.order_change) > o.order_drift)
    last.reason = "order_cg drifts by " + number(last.order_change) +
                  " between the halves of the last window (at most " +
                  number(o.order_drift) + ")";
  else
    last.reason = "the last window starts at a count other than its most frequent one";
  return last;
}

void StationarySeries::add(double t, int stripe_count, double order_cg) {
  if (!std::isfinite(t) || !std::isfinite(order_cg) || (!t_.empty() && !(t > t_.back()))) return;
  t_.push_back(t);
  count_.push_back(stripe_count);
  order_.push_back(order_cg);
}

}  // namespace trayseg
