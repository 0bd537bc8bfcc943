// Internal to `trayseg bench` (bench.hpp): what its parts share.
//   bench.cpp        the thread comparison, the command and its JSON file
//   bench_scale.cpp  --scale: cost per particle-step, memory per disc and
//                    packing time as the tray grows at the same area fractions
//   bench_glue.cpp   --box2d-glue: the Box2D backend's own work around
//                    b2World::Step against bare Steps of the same bodies
//   bench_lammps.cpp --lammps: Debian's LAMMPS on the bench scene against
//                    one thread of the reference, alternated on one core
#pragma once

#include "app/driver/simulation.hpp"
#include "app/io/scenario.hpp"
#include "app/studies/bench.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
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
constexpr double kWarmup = 0.2;
// The cores this process may run on.
std::vector<int> allowed_cores();
// Runs f with the calling thread (and so any process it starts) pinned to
// one core, then restores its mask. Returns false if the core cannot be pinned.
bool on_core(int core, const std::function<void()>& f);  // simulated time before any measurement: past the first contacts (s)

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

// Rounds of one reference thread and one LAMMPS process (`lmp`) on the
// bench scene from `warm` (the thread comparison's warmed-up state),
// alternated on one core; prints each round's rates and their ratio,
// returns the JSON object "lammps". Throws Stopped, or std::runtime_error
// if lmp fails.
nlohmann::ordered_json bench_lammps(const BenchOptions& o, const Scenario& s, const DiscState& warm,
                                    const std::string& lmp);

}  // namespace trayseg::bench_detail
