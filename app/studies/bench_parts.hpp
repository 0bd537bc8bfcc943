// Internal to `trayseg bench` (bench.hpp): what its parts share.
//   bench.cpp        the thread comparison, the command and its JSON file
//   bench_scale.cpp  --scale: cost per particle-step, memory per disc and
//                    packing time as the tray grows at the same area fractions
//   bench_glue.cpp   --box2d-glue: the Box2D backend's own work around
//                    b2World::Step against bare Steps of the same bodies
#pragma once

#include "app/driver/simulation.hpp"
#include "app/io/scenario.hpp"
#include "app/studies/bench.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

namespace trayseg::bench_detail {

// A run the guard stopped ends the bench as a failed `trayseg run` ends.
struct Stopped {
  Outcome outcome;
};

// A bench run: the scenario's backend from `init` on `threads` threads,
// through a Simulation with the guard of `trayseg run`.
Simulation bench_simulation(const Scenario& s, const DiscState& init, int threads);
// Runs `sim` to step `to`; a guard stop throws Stopped.
void run_to(Simulation& sim, std::uint64_t to);
constexpr double kWarmup = 0.2;  // simulated time before any measurement: past the first contacts (s)

// The scenarios of --scale, one per factor in ascending order, each loaded
// and checked against this machine's memory before any work starts.
// Throws ScenarioError (bad input).
std::vector<Scenario> scale_scenarios(const BenchOptions& o);
// Measures them (one thread, alternating rounds), prints the table and
// returns the JSON object "scale". Throws Stopped.
nlohmann::ordered_json bench_scale(const BenchOptions& o, const std::vector<Scenario>& sizes);

// The bench scene on the Box2D backend (run.backend = "box2d"). Throws ScenarioError.
Scenario glue_scenario(const BenchOptions& o);
// Times the full Box2D step against bare Steps from the same state, prints
// the ratio and returns the JSON object "box2d_glue". Throws Stopped.
nlohmann::ordered_json bench_glue(const BenchOptions& o, const Scenario& s);

}  // namespace trayseg::bench_detail
