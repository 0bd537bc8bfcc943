// `trayseg stability` (issue 6): the hard cases of both backends as a report.
//
// Each case builds a scenario and an initial state and runs it on a backend
// (one thread) through a Simulation (app/driver/simulation.hpp), whose guard
// (app/driver/guard.hpp: finite, inside the tray, overlap below 0.5 D, speed
// below 1e5 cm/s) checks the state at every check interval of the case. A
// row records what happened:
//   status: "ok" (ran to the end within the bounds below), "bounds" (ran to
//     the end but beyond a bound), "stopped" (the guard stopped it: the
//     message is the driver's, as `trayseg run` prints it, naming the disc,
//     the step and the likely cause; in a case's second stage it starts
//     "the second stage: " and counts steps from that stage's start) or
//     "refused" (the scenario or initial state was refused before running:
//     the message says why, as `trayseg run` would);
//   max_overlap: the largest overlap / min(D_i, D_j) seen at the checks (1);
//     bound: kOverlapBound (0.15), or twice the compressed start's
//     init.max_overlap when larger;
//   energy: the largest mean kinetic energy per disc seen, over the case's
//     energy scale E0 = max(initial mean kinetic energy per disc, mean over
//     discs of M U^2 / 4 + Gamma / mu) (1), U the free disc's velocity
//     amplitude on the driven tray (eq. 5); bound kEnergyBound (10): a
//     backend that gains energy from its integrator shows up here;
//   outside: 1 if a disc left the tray or went non-finite (the guard says so).
// Cases, their rationale and the measured rows: docs/stability.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace trayseg::stability {

inline constexpr double kOverlapBound = 0.15;  // overlap / min(D_i, D_j) that a healthy case stays below (1)
inline constexpr double kEnergyBound = 10.0;   // largest KE per disc over the case's energy scale (1)

struct Row {
  std::string case_name;     // "dense-glass-0.88"
  std::string backend;       // "reference", "box2d"
  std::string setting;       // "dt=6e-06", "box2d dt=0.001 it=8 sub=1"
  std::string status;        // "ok", "bounds", "stopped", "refused"
  std::string expect;        // what the case expects of this backend: "ok", "refused" or "any"
  std::uint64_t steps = 0;   // time steps run, both stages (1)
  double t_end = 0;          // simulated time reached (s)
  double max_overlap = 0;    // (1)
  double overlap_bound = kOverlapBound;  // (1)
  double energy = 0;         // largest KE per disc / E0 (1)
  double wall_seconds = 0;   // (s)
  std::string message;       // the guard's or the refusal's message; a note for "ok"
};

struct Options {
  std::string out;            // output folder ("" = runs/stability)
  bool quick = false;         // every case 5x shorter (the test suite's version)
  bool force = false;         // write into a non-empty folder
  int jobs = 2;               // cases at once, one thread each (1)
  bool progress = true;       // a line per finished case on stderr
  std::string only;           // run only cases whose name contains one of these comma-separated parts
};

// Whether a row met its case's expectation ("any" always does).
bool met(const Row& r);

// Whether case `name` is selected by Options::only.
bool selected(const std::string& only, const std::string& name);

// Runs every case on every backend it lists; rows in case order.
std::vector<Row> run_cases(const Options& o);

// Writes stability.csv and stability.md into the folder. Exit codes as
// app/driver/run.hpp: 0 every row met its expectation, 1 some did not (the report
// says which), 2 bad options.
int stability_command(const Options& o);

}  // namespace trayseg::stability
