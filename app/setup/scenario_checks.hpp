// The scenario's keys together: the defaults that depend on other keys,
// the lookup of init.file, and the checks of values that are valid one by
// one but not together (a time step that misses the drive, an area fraction
// that cannot be packed, ...). parse_scenario (app/io/scenario.cpp) calls
// them in this order; each throws ScenarioError, which it turns into a
// ScenarioCombinationError naming the file and the overrides.
#pragma once

#include "app/io/scenario.hpp"

#include <string>
#include <vector>

namespace trayseg {

// Steps a drive period must have at least (1): the tray velocity of eq. (2)
// and the drag it exerts are sampled once per step, and with fewer than ~20
// steps per period they are no longer a sinusoid (the rule of thumb of
// t_c/20 for a contact, applied to the drive).
constexpr double kMinStepsPerPeriod = 20;
// The most steps a run may have (1): a run of two discs does 3.5e6 steps/s
// (trayseg run scenarios/stripes.toml --set species.big.count=1 --set
// species.small.count=1 --set run.duration=10 --no-video --threads 1: 1.67e6
// steps in 0.47 s), so 1e12 steps take more than three days of the smallest
// scene, and years of a real one.
constexpr double kMaxSteps = 1e12;

// Keys whose default depends on others: a species given neither
// area_fraction nor count takes the stripes point (0.30 big, 0.34 small;
// not with init.kind = "file"), and run.series_interval not given (NaN) is
// one drive period when the tray is driven, 0.1 s otherwise.
void resolve_defaults(Scenario& s);

// A relative init.file is looked up in the scenario file's folder, then in
// the working directory; s.init_file becomes the absolute path found.
void resolve_init_file(Scenario& s, std::vector<std::string>* warnings);

// The keys together; warnings (valid but questionable values) to *warnings.
void check_consistency(const Scenario& s, std::vector<std::string>* warnings);

}  // namespace trayseg
