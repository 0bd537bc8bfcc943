// The mean force between two fixed discs and its potential (analysis.hpp).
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

}  // namespace trayseg
