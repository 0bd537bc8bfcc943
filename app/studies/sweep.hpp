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
// Classification of a point (documented rules, thresholds in SweepOptions),
// from the dump frames of the last `window` seconds of the run:
//   order    segregation order parameter of the last frame (analysis.hpp)
//   stripes  the last frame's S_x of the big discs has a significant peak
//            (stripe_pattern: S_x(m*) >= its threshold max(20, 0.05 N_b); not
//            "S_x above S_y", since dense big discs layer at the walls)
//   g(r)     of the big discs summed over the window's frames; classify_structure
//   msd      stroboscopic mean-square displacement of the big discs across the
//            window, in units of D_b^2: the window's frames within 0.02
//            periods of a whole number of drive periods after the dump's
//            first frame (is_stroboscopic, physics/analysis/analysis.hpp: the
//            rule of analyze; every frame without a drive)
//   striped = stripes and order >= order_segregated
//   G  (glass)                 not striped and msd < msd_glass
//   M  (mixed)                 not striped otherwise
//   CS (crystalline stripes)   striped and g(r) has the sqrt(3) D_b peak
//   LS (liquid stripes)        striped otherwise
// The order parameter alone does not separate M from stripes: in a dilute
// mixture the oscillating small discs clear a shell around each big disc, so
// a big disc's close neighbours are mostly big (order ~0.4 at (0.1, 0.1)
// within 2 s) without any stripe.
//
// Outputs in DIR: pNNN/ (one run folder per point), logs/pNNN.log,
// sweep.json (the grid, per-point status), phase_diagram.csv (per point: the
// grid values, class, order, m_star, Sx_peak, Sy_peak, S_threshold,
// orientation, structure, sqrt3 peak, psi6, msd, wall time) and phase_diagram.png (a thumbnail of each final state at its
// place in the grid, labelled with its class). With a run.seed axis of two
// or more seeds, also ensemble.csv: per setting of the other axes, the
// seeds pooled (mean, sd and standard error of the order parameter, of m*
// and of S_x(m*); tallies of m* and of the classes), for error bars over seeds.
#pragma once

#include <string>
#include <vector>

namespace trayseg {

struct SweepOptions {
  std::string scenario;                // scenario file
  std::string out;                     // output folder ("" = runs/sweep_<scenario name>)
  std::vector<std::string> overrides;  // key=value for every point
  std::vector<std::string> grid;       // key=v1,v2,...: the axes (first = horizontal)
  int jobs = 0;                        // runs at once (runs; 0 = all cores)
  bool video = false;                  // video.mp4 per point (off: thumbnails come from the dumps)
  bool progress = true;                // progress lines on stderr (bool)
  double window = 10.0;                // classification window at the end of each run (s)
  double order_segregated = 0.25;      // order parameter above which a state is segregated (1)
  double msd_glass = 0.05;             // msd over the window below which a state is arrested (D_b^2)
};

int sweep_command(const SweepOptions& options, const std::string& self_exe);

}  // namespace trayseg
