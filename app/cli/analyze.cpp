// `trayseg analyze`: the analysis measures of a run folder or dump
// (app/studies/analyze.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/analyze.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_analyze(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* c = app.add_subcommand(
      "analyze", "analysis measures of every frame of a run folder or LAMMPS dump: analysis.csv, analysis.json, g_r.csv, "
      "interface_spectrum.csv");
  c->add_option("dir", o->input, "run folder (dump.lammpstrj [+ scenario.toml]) or a dump file")->required();
  add_out_option(c, o->out, "output folder, or FILE.csv (default: the input's folder)");
  c->add_option("--scenario", o->scenario, "scenario file for the drive, masses and time step (default DIR/scenario.toml)");
  c->add_option("--frequency", o->frequency, "drive frequency without a scenario (Hz; 0 = no drive)");
  c->add_option("--dt", o->dt, "time per step without a scenario, for frames without ITEM: TIME (s)");
  c->add_option("--gr-bin", o->gr_bin, "g(r) bin width (units of D_b, default 0.05)");
  c->add_option("--gr-rmax", o->gr_rmax, "g(r) range (units of D_b, default 4)");
  c->add_option("--psi6-cutoff", o->psi6_cutoff, "psi_6 neighbour cut-off (units of (D_i + D_j)/2, default 1.4)");
  c->add_option("--interface-bin", o->interface_bin, "interface bin width (cm, default 1)");
  c->add_option("--cluster-min", o->cluster_min, "smallest cluster with a shape (discs, default 10)");
  c->add_option("--growth-from", o->growth_from, "interface growth-rate window start (s)");
  c->add_option("--growth-to", o->growth_to, "interface growth-rate window end (s)");
  c->add_option("--average-from", o->average_from, "average g(r) over the frames from this time (s; default: the last half)");
  c->add_option("--stationary-window", o->stationary_window,
                "shortest stationary stretch at the run's end (s, default 500; analysis.json \"stationarity\")");
  return {c, [o] { return analyze_command(*o); }};
}

}  // namespace trayseg::cli
