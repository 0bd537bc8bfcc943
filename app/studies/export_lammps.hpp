// `trayseg export-lammps`: a scenario as a LAMMPS deck (input script, data
// file, run.sh) that runs the same scene as the reference backend, and
// whose outputs (dump.lammpstrj, series.csv) trayseg reads back.
//
// The deck (docs/lammps.md has the full story):
//   units cgs, dimension 2, atom_style sphere, boundary p f p;
//   pair_style granular, one pair_coeff per type pair:
//     hooke k_n gamma_n ... damping mass_velocity, so the dashpot force is
//     gamma_n m_eff v_n with gamma_n of that pair (e exact for mixed pairs);
//   walls y = 0 and y = Ly: fix wall/gran granular, the same law with the
//     wall as an infinite mass (m_eff = M_i), one fix per species and wall
//     (the per-atom wall forces give the wall pressure);
//   drag and noise: fix langevin per species, damp = M/mu, T = (Gamma/mu)/k_B
//     (fix viscous, gamma = mu, when Gamma = 0: no random numbers), plus fix
//     addforce mu v_tray(t), v_tray = A w sin(w t), w = 2 pi nu;
//   the initial state of build_initial_state (data file, ids in disc order,
//     type 1 = big, 2 = small);
//   dumps in the format trayseg writes (ITEM: ATOMS id type radius x y vx vy)
//     every run.dump_interval, series.csv every run.series_interval.
// Each line of the script names the scenario key(s) it comes from.
//
// Refused (ScenarioError naming the key, exit 2, nothing written): what
// LAMMPS cannot run faithfully, see check_lammps_exportable.
#pragma once

#include "physics/backend.hpp"
#include "app/io/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace trayseg {

// File names inside the export folder.
inline constexpr const char* kLammpsScript = "in.trayseg";
inline constexpr const char* kLammpsData = "data.trayseg";
inline constexpr const char* kLammpsRunScript = "run.sh";
inline constexpr const char* kLammpsDump = "dump.lammpstrj";   // written by LAMMPS
inline constexpr const char* kLammpsSeries = "series.csv";     // written by LAMMPS

// Boltzmann constant of LAMMPS's cgs units (erg/K): fix langevin takes a
// temperature, so kT (erg) is passed as T = kT / k_B.
inline constexpr double kLammpsBoltzmannCgs = 1.3806504e-16;

struct LammpsDeck {
  std::string script;    // in.trayseg
  std::string data;      // data.trayseg
  std::string run_sh;    // run.sh
  std::uint64_t steps = 0;         // time steps of the run (1)
  std::uint64_t dump_every = 0;    // steps between dump frames (1)
  std::uint64_t series_every = 0;  // steps between rows of series.csv (1)
  std::uint32_t seed_big = 0, seed_small = 0;  // fix langevin seeds (0 when Gamma = 0)
};

// Throws ScenarioError (message: source, key, value, why) when the deck would
// differ from the scenario: Gaussian noise (fix langevin draws uniform
// variates), run.dt above the stability limit of the stiffest contact (checked
// whatever run.backend says: the deck integrates the springs with run.dt),
// discs held fixed, disc centres outside 0 <= y < Ly (LAMMPS's fixed y
// boundary would lose them).
void check_lammps_exportable(const Scenario& s, const DiscState& init);

// The deck for scenario s starting from `init` (build_initial_state(s)).
// Calls check_lammps_exportable first.
LammpsDeck make_lammps_deck(const Scenario& s, const DiscState& init);

struct ExportLammpsOptions {
  std::string scenario;                // scenario file
  std::string out;                     // output folder ("" = runs/lammps_<scenario name>)
  std::vector<std::string> overrides;  // key=value
  bool force = false;                  // allow writing into a non-empty folder
};

// Writes in.trayseg, data.trayseg, run.sh, scenario.toml (resolved) and
// summary.json (backend "lammps", status "exported") into the folder.
// Exit codes as run_command: 0 written, 1 I/O error, 2 refused.
int export_lammps_command(const ExportLammpsOptions& options);

}  // namespace trayseg
