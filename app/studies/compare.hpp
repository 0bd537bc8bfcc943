// `trayseg compare`: the reference backend and Box2D from one initial state
// and one seed, side by side, in one of two modes.
//
// Own steps (the default): each backend at a step that its own accuracy
// allows. The reference at the scenario's run.dt, which must be at most
// kCompareReferenceMaxDt = 2.5e-5 s, the reference step of the full
// accuracy report (docs/accuracy.md: every error within its tolerance at
// its one contact phase); a larger run.dt is refused (exit 2). Scanned
// over where a contact starts, the restitution error there is 0.97%, and
// the contact-level recommendation is 1.5e-5 s (statistics and
// segregation: 2e-4 s, docs/accuracy.md); the ceiling stays at the step
// the REPRODUCTION runs use (2e-5, 2.5e-5 s), as a comparison reads
// every kind of observable at once. Box2D
// at its own step (box2d.dt, or the automatic one from the density). The
// two are sampled at common times t_k = k run.series_interval: each backend
// at step steps_of(t_k, its dt), so a sample's state lies within dt/2 of
// t_k (compare.json "sample_times" gives the largest offsets; 0 when the
// interval is a whole number of both steps). The noise is keyed by (seed,
// step, disc): with different steps the two backends feel different noise
// from the first step on, so the per-disc position difference grows at
// once and says nothing about the backends' dynamics; compare.json says so
// and gives no decorrelation time (nor the overlay video) unless the two
// steps happen to be equal. The statistics are averaged over the second
// half of the run.
//
// Same step (--same-step, the decorrelation study): both backends at one
// step, so one noise history, and the position difference measures how
// fast the two dynamics part. The step is Box2D's (box2d.dt, or the
// automatic one from the density), but at most the reference's cap = 1/2
// of the stability limit of the stiffest isolated contact (contact_law.hpp),
// rounded down to two significant digits; run.dt is not used. The limit
// itself is that of one isolated pair; a disc squeezed between several
// contacts is stiffer (a chain of equal springs has its fastest mode at
// twice the pair frequency, which halves the limit): at the bare limit
// (5.1e-4 s for the paper's small-small pairs) the stripes state heats to
// kT ~ 4e4 erg within 5 s, at half of it (2.5e-4 s) it stays at kT ~ 1 erg.
// That is ten times the reference's ceiling here: the reference it runs
// is a degraded one (a note says so whenever the common step is above
// kCompareReferenceMaxDt). compare.json records the Box2D
// step asked for, the limit, the cap and whether it was applied. A smaller
// common step is chosen with --set box2d.dt=...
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
//   compare.csv   one row per run.series_interval (t = 0 included) and at the end:
//                 t (the sample's nominal time, s: see the modes above),
//                 dr_mean_Db, dr_max_Db (per-disc distance |r_ref - r_box2d|,
//                 minimum image in x, over D_b = species.big.diameter), then for
//                 each backend (suffix _reference, _box2d) kT_big, kT_small,
//                 kT_ratio = kT_big / kT_small (nan while a kT is 0),
//                 order (segregation order parameter), m_star (peak of S_x of
//                 the big discs), Sx_peak = S_x(m_star), Sy_peak = max_m S_y(m)
//                 (physics/analysis/analysis.hpp has the definitions). At t = 0 dr is
//                 not 0 but ~1e-16 D_b: Box2D stores x - Lx/2 and adds Lx/2
//                 back in read_state, rounding some discs by one ulp of Lx/2
//   compare.json  the mode, the time steps and the sample times, the
//                 decorrelation time with one noise history (the first sample
//                 with dr_mean_Db > threshold, default 0.5; the first times past
//                 1e-3, 1e-2, 1e-1, 1 D_b too), time averages of the statistical
//                 observables per backend (from the decorrelation time on; the
//                 second half of the run if it is never reached or with two
//                 noise histories) with their difference, settings, wall
//                 times, Box2D counters
//   compare.mp4   the two backends side by side (reference left, Box2D right;
//                 stacked, reference on top, when two frames side by side would
//                 be wider than 1920 px), each labelled REFERENCE / BOX2D in
//                 its overlay band;
//                 one frame per video.speedup / video.fps of simulated time
//   compare_overlay.mp4  (one noise history only) the early phase: the reference drawn filled (species
//                 colours, no rims), Box2D's discs as black rings on top; one
//                 frame per overlay_speedup / video.fps of simulated time
//                 (default 0.25: quarter speed), from t = 0 to the first frame
//                 after the first sample past the decorrelation threshold
//   compare.png   drawn by gnuplot from compare.csv with compare.gp (written
//                 beside it; redraw with `gnuplot compare.gp` in DIR): position
//                 difference (mean and max, log y; with one noise history the
//                 threshold and decorrelation time marked), kT ratio, order parameter and m* of both
//                 backends. Without gnuplot: a warning, compare.gp and no PNG
//   scenario.toml the resolved scenario of the reference (run.dt and box2d.dt
//                 the steps each backend ran at, the same with --same-step;
//                 `trayseg run` of it with --set run.backend=box2d runs Box2D)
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
  bool same_step = false;             // both backends at one step (one noise history); default: each at its own
};

// The largest run.dt of the reference in the own-steps mode (s): the full
// accuracy report's reference step (docs/accuracy.md; see the top of this file).
constexpr double kCompareReferenceMaxDt = 2.5e-5;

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
  bool same_step = false;   // the mode: --same-step
  double reference_dt = 0;  // (s)
  double box2d_dt = 0;      // (s)
  bool box2d_automatic = false;  // Box2D's own step came from the density (box2d.dt = 0)
  CompareTimeStep common;   // the one-step rule and its numbers (the step of --same-step)
  // One noise history (equal steps): the position difference measures the dynamics.
  bool one_noise_history() const { return reference_dt == box2d_dt; }
};

// Own steps: throws ScenarioError naming run.dt when it is above
// kCompareReferenceMaxDt.
CompareSteps compare_steps(const Scenario& s, bool same_step);

// Exit codes as run_command: 0 done, 1 a backend was stopped by the guard or
// an error (I/O), 2 bad input (refused before any folder is made), 128 +
// signal when interrupted.
int compare_command(const CompareOptions& options);

}  // namespace trayseg
