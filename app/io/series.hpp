// series.csv of a run: a row every run.series_interval, the base columns
// then the cheap structure measures of physics/analysis/analysis.hpp
// (live_measures). The README lists the columns with their units.
#pragma once

#include "physics/analysis/observables.hpp"
#include "physics/backend.hpp"

#include <string>

namespace trayseg {

std::string series_header(const Model& m);

// One row at time t (s). `have_interval`: d covers an interval (every row
// but the first), so wall_pressure (the mean normal force per unit wall
// length over it, dyn/cm) is written; the first row leaves it empty.
std::string series_row(double t, const Diagnostics& d, bool have_interval, const DiscState& state, const Model& m);

}  // namespace trayseg
