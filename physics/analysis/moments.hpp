// Mean, sample standard deviation and standard error of the mean: the one
// definition that sweeps (ensemble.csv), the accuracy report and compare use.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace trayseg {

struct Moments {
  std::size_t n = 0;                                      // values (1)
  double mean = std::numeric_limits<double>::quiet_NaN();  // NaN without values
  double sd = std::numeric_limits<double>::quiet_NaN();    // sample standard deviation (n - 1); NaN below 2 values
  double sem = std::numeric_limits<double>::quiet_NaN();   // standard error of the mean, sd / sqrt(n)
};

// Two passes (the mean, then the squared deviations from it), so a sample
// with a large mean and a small spread loses no digits.
inline Moments moments(const std::vector<double>& v) {
  Moments m;
  m.n = v.size();
  if (v.empty()) return m;
  double sum = 0;
  for (double x : v) sum += x;
  m.mean = sum / double(v.size());
  if (v.size() < 2) return m;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(ss / double(v.size() - 1));
  m.sem = m.sd / std::sqrt(double(v.size()));
  return m;
}

}  // namespace trayseg
