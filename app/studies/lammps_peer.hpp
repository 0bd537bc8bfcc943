// The LAMMPS peer row of `trayseg accuracy` (issues 6 and 7): the same
// measurements as the reference and Box2D rows (app/studies/accuracy.hpp), made by
// running exported decks (app/studies/export_lammps.hpp) with Debian's `lmp`, one
// process and one core per deck, and reading their dumps and series back.
//
// What differs from the in-process backends, and why:
//   cost: LAMMPS's own "Loop time" of the run (set-up and file reading not
//     counted), from the warmed-up state of the scene;
//   collisions: all 25 cases in one deck, each started at the surface gap
//     v * 2 ms so that every contact begins at t = 2 ms and one dump per
//     step over the contacts resolves the contact time (the reference uses a
//     0.01 cm gap; without drag or drive the gap does not change e or t_c);
//   free disc and chains: one deck each, as the reference sets them up;
//   statistical: LAMMPS's fix langevin draws its own random numbers, so the
//     runs share the reference's initial states but not its noise history;
//     kT and g(r) come from dump frames every sample interval, the wall
//     pressure from the deck's series.csv (a mean over every step).
#pragma once

#include "app/studies/accuracy.hpp"
#include "app/io/scenario.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace trayseg::accuracy {

// The LAMMPS binary: $TRAYSEG_LMP if set, else `lmp` on PATH; "" if none.
std::string find_lammps();

// A series.csv (trayseg's or a deck's): one map per row, column -> value;
// empty fields are left out. Throws std::runtime_error if it cannot be read.
std::vector<std::map<std::string, double>> read_series(const std::filesystem::path& p);

struct LammpsPeer {
  std::string lmp;              // binary
  std::filesystem::path work;   // decks go into subfolders of this
};

// One run of a deck: the summed "Loop time" of its `run` commands (s), the
// steps and atoms LAMMPS reported.
struct LammpsRun {
  double loop_seconds = 0;
  std::uint64_t steps = 0;
  std::size_t atoms = 0;
};

// Writes the deck of `s` from `init` into `dir` and runs it there (log.lammps,
// screen.txt). Throws std::runtime_error naming the folder if lmp fails.
LammpsRun run_lammps(const LammpsPeer& p, const Scenario& s, const DiscState& init,
                     const std::filesystem::path& dir);

// The measurements of accuracy.hpp for LAMMPS at time step dt (s). `scene`
// is the cost and statistical scenario; each uses its own subfolder of
// `dir`. Large dumps are deleted once read.
Cost measure_lammps_cost(const LammpsPeer& p, double dt, const Scenario& scene, const DiscState& warm,
                         double seconds, const std::filesystem::path& dir);
Deterministic measure_lammps_deterministic(const LammpsPeer& p, double dt, const std::filesystem::path& dir);
StatRun measure_lammps_stat_run(const LammpsPeer& p, double dt, const Scenario& scene, const DiscState& init,
                                std::uint64_t seed, const StatOptions& o, const std::filesystem::path& dir);

}  // namespace trayseg::accuracy
