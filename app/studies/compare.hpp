// `trayseg compare`: the reference backend and Box2D from one initial state,
// with the same seed and the same time step (so one noise history, keyed by
// (seed, step, disc)), side by side.
//
// Time step: the Box2D step (box2d.dt, or the automatic one from the
// density), but at most the reference's cap = 1/2 of the stability limit of
// the stiffest isolated contact (contact_law.hpp), rounded down to two
// significant digits. The limit itself is that of one isolated pair; a disc
// squeezed between several contacts is stiffer (a chain of equal springs has
// its fastest mode at twice the pair frequency, which halves the limit): at
// the bare limit (5.1e-4 s for the paper's small-small pairs) the stripes
// state heats to kT ~ 4e4 erg within 5 s, at half of it (2.5e-4 s) it stays
// at kT ~ 1 erg. compare.json records the Box2D step asked for, the limit,
// the cap and whether it was applied. A smaller common step is chosen with
// --set box2d.dt=...
//
// Each backend runs in its own trayseg::Simulation (app/driver/simulation.hpp)
// on its own std::thread (one core each, the reference with one worker
// thread), in lock-step up to each common stop (a sample or a video frame);
// everything else (analysis, drawing, files) runs on the calling thread while
// both wait. The driver's guard checks both: a blow-up of either ends compare
// as it ends `trayseg run` (the same "error: " message, exit code 1,
// compare.json status "failed" with the message and its fields, the outputs
// written so far closed).
//
// Outputs in DIR (default runs/compare_<scenario name>):
//   compare.csv   one row per run.series_interval (t = 0 included):
//                 t, dr_mean_Db, dr_max_Db (per-disc distance |r_ref - r_box2d|,
//                 minimum image in x, over D_b = species.big.diameter), then for
//                 each backend (suffix _reference, _box2d) kT_big, kT_small,
//                 kT_ratio = kT_big / kT_small (nan while a kT is 0),
//                 order (segregation order parameter), m_star (peak of S_x of
//                 the big discs), Sx_peak = S_x(m_star), Sy_peak = max_m S_y(m)
//                 (physics/analysis/analysis.hpp has the definitions). At t = 0 dr is
//                 not 0 but ~1e-16 D_b: Box2D stores x - Lx/2 and adds Lx/2
//                 back in read_state, rounding some discs by one ulp of Lx/2
//   compare.json  time step, decorrelation time (the first sample with
//                 dr_mean_Db > threshold, default 0.5; the first times past
//                 1e-3, 1e-2, 1e-1, 1 D_b too), time averages of the statistical
//                 observables per backend from the decorrelation time on (the
//                 second half of the run if it is never reached) with their
//                 difference, settings, wall times, Box2D counters
//   compare.mp4   the two backends side by side (reference left, Box2D right;
//                 stacked, reference on top, when two frames side by side would
//                 be wider than 1920 px), each labelled REFERENCE / BOX2D in
//                 its overlay band;
//                 one frame per video.speedup / video.fps of simulated time
//   compare_overlay.mp4  the early phase: the reference drawn filled (species
//                 colours, no rims), Box2D's discs as black rings on top; one
//                 frame per overlay_speedup / video.fps of simulated time
//                 (default 0.25: quarter speed), from t = 0 to the first frame
//                 after the first sample past the decorrelation threshold
//   compare.png   drawn by gnuplot from compare.csv with compare.gp (written
//                 beside it; redraw with `gnuplot compare.gp` in DIR): position
//                 difference (mean and max, log y, threshold and decorrelation
//                 time marked), kT ratio, order parameter and m* of both
//                 backends. Without gnuplot: a warning, compare.gp and no PNG
//   scenario.toml the resolved scenario (run.dt = box2d.dt = the common step;
//                 run.backend is set per backend)
//   failure_state.lammpstrj  after a guard stop: the state it refused
#pragma once

#include "app/io/scenario.hpp"

#include <string>
#include <vector>

namespace trayseg {

struct CompareOptions {
  std::string scenario;               // scenario file
  std::string out;                    // output folder ("" = runs/compare_<scenario name>)
  std::vector<std::string> overrides; // key=value, applied to both backends
  bool force = false;                 // allow writing into a non-empty folder
  bool progress = true;               // progress line on stderr
  bool video = true;                  // write compare.mp4 and compare_overlay.mp4
  double threshold = 0.5;             // decorrelation: mean position difference (D_b)
  double overlay_speedup = 0.25;      // simulated s per video s of compare_overlay.mp4 (1)
};

// The common time step of a comparison (see the top of this file).
struct CompareTimeStep {
  double box2d_dt = 0;         // Box2D's own step for the scenario (s)
  double reference_limit = 0;  // stability limit of the stiffest isolated contact (s)
  std::string stiffest;        // that contact: "small-small", "big-wall", ...
  double cap = 0;              // largest common step the comparison allows (s)
  double dt = 0;               // min(box2d_dt, cap) (s)
  bool capped = false;         // box2d_dt was above the cap
};

constexpr double kCompareCapFactor = 0.5;  // cap = this x reference_limit, 2 digits, rounded down

CompareTimeStep compare_time_step(const Scenario& s);

// The steps a comparison runs its backends at.
struct CompareSteps {
  bool same_step = true;
  double reference_dt = 0;  // (s)
  double box2d_dt = 0;      // (s)
  CompareTimeStep common;   // the one-step rule and its numbers
};

// Throws ScenarioError when the scenario does not allow the comparison.
CompareSteps compare_steps(const Scenario& s);

// Exit codes as run_command: 0 done, 1 a backend was stopped by the guard or
// an error (I/O), 2 bad input (refused before any folder is made), 128 +
// signal when interrupted.
int compare_command(const CompareOptions& options);

}  // namespace trayseg
