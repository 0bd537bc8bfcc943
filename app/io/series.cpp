#include "app/io/series.hpp"

#include "physics/analysis/analysis.hpp"

#include <cstdio>

namespace trayseg {

std::string series_header(const Model& m) {
  std::string h = "t,ke_big,ke_small,kT_big,kT_small,max_overlap_over_D,wall_pressure";
  for (const auto& c : live_measures(DiscState{}, m)) h += "," + c.first;
  return h + "\n";
}

std::string series_row(double t, const Diagnostics& d, bool have_interval, const DiscState& state, const Model& m) {
  const auto k = species_kinetics(state, m);
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,", t, k[0].kinetic_energy, k[1].kinetic_energy,
                k[0].kT, k[1].kT, d.max_overlap);
  std::string row = buf;
  if (have_interval) {
    std::snprintf(buf, sizeof buf, "%.9g", (d.wall_force_bottom + d.wall_force_top) / (2 * m.Lx));
    row += buf;
  }
  for (const auto& c : live_measures(state, m)) {
    std::snprintf(buf, sizeof buf, ",%.6g", c.second);
    row += buf;
  }
  return row + "\n";
}

}  // namespace trayseg
