// The initial discs of a scenario: "mixed", "layers" or "file".
#pragma once

#include "app/driver/guard.hpp"
#include "app/io/scenario.hpp"
#include "physics/backend.hpp"

#include <string>

namespace trayseg {

// Discs per species from area fraction (eq. 6) or count:
// N = round(Phi 4 Lx Ly / (pi <D^2>)), <D^2> = D^2 + sd^2.
std::int64_t species_count(const SpeciesSpec& sp, double Lx, double Ly);

// Throws ScenarioError when the state cannot be built (for example, the
// packing jams before the requested area fraction). Discs start at rest.
DiscState build_initial_state(const Scenario& s);

// The depletion scene (Fig. 2): the scenario's two big discs held fixed at
// mid-height, centred on the tray, their surfaces `gap` apart along x (cm),
// and the small discs packed around them (overlap-free, from the seed).
// Throws ScenarioError unless the scenario has exactly two big discs.
DiscState build_fixed_pair_state(const Scenario& s, double gap);

// Refuses (ScenarioError naming the scenario, and init.file if it gave the
// state) an initial state that a run's guard would stop at once: not
// finite, outside the tray, too fast (app/driver/guard.hpp). Every command
// that builds backends from a scenario calls it first.
void check_initial_state(const Scenario& s, const DiscState& init, const std::string& backend);
// The same refusal for a trip found otherwise (the backend's overlap check).
[[noreturn]] void refuse_initial_state(const Scenario& s, const DiscState& init, const std::string& backend,
                                       GuardTrip trip);

// Area fraction actually covered by species sp (0 big, 1 small) of a state.
double area_fraction(const DiscState& d, int sp, double Lx, double Ly);

}  // namespace trayseg
