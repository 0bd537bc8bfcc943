// `trayseg depletion`: the depletion scene of the paper's Fig. 2. Two big
// discs held fixed at surface gap r in a bath of small discs (no drive,
// noise on); the mean force between them along the line of centres, F(r),
// and the potential V(r) = integral from r to r_max of F, V(r_max) = 0, in
// units of kT = Gamma / mu_s.
//
// One run per gap, from its own packed start (build_fixed_pair_state), with
// its own seed: derived_seed(run.seed, the gap in nm) (physics/model/noise.hpp)
// for the packing and the noise, so the gaps are independent samples, and a
// gap gives the same result whatever the other gaps asked for: equilibrate for --equilibrate s, then average the
// force over run.duration s in --blocks blocks; the error bar is the
// standard error of the block means (blocks of a few seconds are far longer
// than the force's correlation time, ~tau_s = 0.09 s). Gaps run concurrently,
// one per core; the results do not depend on how many run at once.
//
// Each gap runs through a Simulation with the guard of `trayseg run`: a gap
// whose run it stops (or that fails otherwise) ends the command as a failed
// run ends: "error: " + the driver's message on stderr, depletion.json with
// status "failed", the message (failure) and failure_details (gap_cm, disc,
// step, time, backend, what, likely_cause), no depletion.csv, exit 1.
//
// F > 0 pushes the discs apart. The error of V adds the gaps' errors in
// quadrature with the trapezoid weights (the gaps are independent runs).
//
// Outputs in DIR (default runs/depletion_<scenario name>):
//   depletion.csv   gap_cm, force_dyn, force_err_dyn, V_over_kT, V_err_over_kT,
//                   small_discs, kT_small_measured_erg (per gap: the bath's
//                   kT from M <|v - <v>|^2> / 2, mean of the block-end samples),
//                   V_over_kT_bath, V_err_over_kT_bath (V in units of the
//                   bath's measured kT, the mean of that column over the gaps)
//   depletion.json  status ("completed" or "failed"), kT (= Gamma / mu_s, the unit of V) and the bath's measured kT, the maximum and minimum of V/kT and their gaps,
//                   V(0)/kT, settings, wall time; the paper's expectation
//   depletion.png   F(r) and V(r)/kT (gnuplot; depletion.gp beside it)
//   scenario.toml   the resolved scenario
#pragma once

#include <string>
#include <vector>

namespace trayseg {

struct DepletionOptions {
  std::string scenario;                // scenario file
  std::string out;                     // output folder ("" = runs/depletion_<scenario name>)
  std::vector<std::string> overrides;  // key=value
  std::string gaps = "0:0.05:2.1";     // surface gaps (cm): first:step:last, or a comma list
  double equilibrate = 2.0;            // time before averaging (s)
  int blocks = 20;                     // blocks of the average (1)
  int threads = 0;                     // gaps run at once (gaps; 0 = all cores)
  bool force = false;                  // allow writing into a non-empty folder
  bool progress = true;                // progress lines on stderr
};

// Parses "a:step:b" (inclusive, to within step/1000) or "g1,g2,..."; throws
// ScenarioError naming the flag.
std::vector<double> parse_gaps(const std::string& text);

int depletion_command(const DepletionOptions& options);

}  // namespace trayseg
