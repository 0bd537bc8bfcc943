// `trayseg sweep`: a grid of scenario overrides, one `trayseg run` per point
// (separate processes, --jobs at once, one thread each), then each point's
// final state classified as in the paper's Fig. 1.
//
//   trayseg sweep scenarios/stripes.toml
//       --grid species.small.area_fraction=0.10,0.34,0.50
//       --grid species.big.area_fraction=0.10,0.30,0.50 --out runs/phase
// (one command line).
//
// Resumable: running the same command again on the same folder skips every
// point whose summary.json says "completed" and runs the others anew (a
// point's run is short enough to redo; its folder is overwritten). A folder
// holding another sweep (another scenario, grid or --set) is refused.
//
// Continued: with --from PREV each point starts from the last frame of
// PREV's completed point with the same values on PREV's axes (an axis PREV
// did not have, run.seed say, is free; init.kind = "file"),
// for runs that were not stationary yet: tray time restarts at 0, at the
// drive phase of a whole number of periods when PREV's runs ended on one.
// Any subset of PREV's grid may be continued; give another run.seed, or
// the noise repeats PREV's from its first step (warned).
//
// Classification of a point (documented rules, thresholds in SweepOptions;
// phase_class below), from the dump frames of the last `window` seconds:
//   order_cg coarse-grained segregation order parameter of the last frame
//            (coarse_segregation, physics/analysis/analysis.hpp: cells of
//            3 D_b, 0 for labels at random, 1 for pure cells)
//   bands    the last frame's real-space stripe count (stripe_profile: big-
//            rich bands of the big fraction along x, >= 2 cm wide and >= 4
//            binomial standard errors from the mean)
//   g(r)     of the big discs summed over the window's frames; classify_structure
//   msd      stroboscopic mean-square displacement of the big discs across the
//            window, in units of D_b^2: the window's frames within 0.02
//            periods of a whole number of drive periods after the dump's
//            first frame (is_stroboscopic, physics/analysis/analysis.hpp: the
//            rule of analyze; every frame without a drive)
//   striped = bands >= 1 and order_cg >= order_cg_segregated
//   G  (glass)                 not striped and msd < msd_glass
//   M  (mixed)                 not striped otherwise
//   CS (crystalline stripes)   striped and g(r) has the sqrt(3) D_b peak
//   LS (liquid stripes)        striped otherwise
// Stationarity (stationarity(), physics/analysis/analysis.hpp: the stripe
// count and order_cg of every stroboscopic frame, with stationary_window)
// is reported beside the class, not folded into it: a class read before
// the run is stationary is marked so in phase_diagram.csv (stationary = 0),
// and ensemble.csv counts the stationary seeds.
// Until issue 21 the rule was "S_x(m*) significant and order >= 0.25" with
// the old neighbour order parameter, which reads 0.39-0.75 on driven mixed
// states, so it excluded nothing, and S_x miscounts unequal stripes. The
// threshold order_cg_segregated = 0.35 was fixed from these measurements
// (analysis.hpp; 40 x 20, dt 2.5e-5 s, reference), before any sweep used it:
//   order_cg, packed random mixtures (t = 0)             -0.06 .. 0.08
//   order_cg, M points (0.05|0.10, 0.10|0.30|0.50), seeds 1-2, every
//     frame of 5 s                                       -0.06 .. 0.25
//   order_cg, stripes (0.34, 0.30), seeds 1 and 5: 10 s 0.23-0.29, 20-40 s
//     0.29-0.49, 50-87 s                                  0.41 .. 0.54
//   order_cg, layers (driven 5 s)                        0.90
//   30 s, seed 3, every 2.5 s: (0.10, 0.10) 0.03-0.23, stripe count 0: M;
//     (0.10, 0.50) rises to 0.38-0.48 from 20 s on, with one small-rich
//     channel across the tray (stripe count 0-1): that point segregates
//     under the drive (the old order reads 0.84-0.88 there).
//   stripe_count_rs: 0 in every frame of the M points; 1-5 in the stripes
//     from 10 s on (m* 5 at 87 s where the bands are 11.4, 10.7 and 3.4 cm)
// 0.35 lies between the M points' largest value and the stationary stripes'
// smallest: nascent stripes (< 30 s) still read M.
// phase_diagram.csv keeps "order" (the old parameter) and m_star as columns.

// Outputs in DIR: pNNN/ (one run folder per point), logs/pNNN.log,
// sweep.json (the grid, per-point status), phase_diagram.csv (per point: the
// grid values, class, order, m_star, Sx_peak, Sy_peak, S_threshold,
// orientation, structure, sqrt3 peak, psi6, msd, wall time, then order_cg,
// stripe_count_rs, big_band_mean, stationary (0/1), stationary_since (s))
// and phase_diagram.png (a thumbnail of each final state at its
// place in the grid, labelled with its class). With a run.seed axis of two
// or more seeds, also ensemble.csv: per setting of the other axes, the
// seeds pooled (mean, sd and standard error of the order parameter, of m*
// and of S_x(m*); tallies of m* and of the classes; then mean and standard
// error of order_cg and of stripe_count_rs, its tally, the stationary
// seeds), for error bars over seeds.
#pragma once

#include <string>
#include <vector>

#include "physics/analysis/analysis.hpp"

namespace trayseg {

struct SweepOptions {
  std::string scenario;                // scenario file
  std::string out;                     // output folder ("" = runs/sweep_<scenario name>)
  std::vector<std::string> overrides;  // key=value for every point
  std::vector<std::string> grid;       // key=v1,v2,...: the axes (first = horizontal)
  std::string from;                    // a completed sweep's folder: each point continues its point ("" = none)
  int jobs = 0;                        // runs at once (runs; 0 = all cores)
  bool video = false;                  // video.mp4 per point (off: thumbnails come from the dumps)
  bool progress = true;                // progress lines on stderr (bool)
  bool no_run = false;                 // start no run: the table of the points completed so far (bool)
  double window = 10.0;                // classification window at the end of each run (s)
  double stationary_window = StationarityOptions{}.window;  // shortest stationary stretch at a run's end (s)
  double order_cg_segregated = 0.35;   // order_cg from which a state is segregated (1)
  double msd_glass = 0.05;             // msd over the window below which a state is arrested (D_b^2)
};

int sweep_command(const SweepOptions& options, const std::string& self_exe);

// What a point's class rests on (the rules above).
struct PhaseMeasures {
  double order_cg = 0;      // coarse_segregation of the last frame (1)
  int stripe_count_rs = 0;  // stripe_profile count of the last frame (stripe pairs)
  double msd = 0;           // stroboscopic MSD of the big discs over the window (D_b^2); NaN if unknown
  bool sqrt3_peak = false;  // g(r) over the window has the sqrt(3) D_b peak
};

// "M", "G", "LS" or "CS" by the rules above.
std::string phase_class(const PhaseMeasures& m, const SweepOptions& o);

}  // namespace trayseg
