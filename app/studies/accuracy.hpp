// `trayseg accuracy` (issue 6): what each backend setting costs in time and
// in accuracy, against a converged reference run. docs/accuracy.md explains
// how to read the report.
//
// Every setting (backend, dt, and for Box2D velocity iterations and
// sub-steps) is measured three ways:
//   cost: particle-steps per second and wall seconds per simulated second on
//     the scenario (scenarios/stripes.toml, 993 discs), one thread, all
//     settings timed in the same process one after the other;
//   deterministic observables (no drive or noise unless stated): the free
//     disc on the driven tray (velocity and displacement amplitude and lag
//     of both species), head-on restitution and contact time for big-big,
//     big-small, small-small, big-wall and small-wall at 0.1..200 cm/s, each
//     at --phases (100) starts of the contact within a step, the worst case
//     against the law, and two three-disc chains (a disc hitting two
//     touching discs in a line);
//   statistical observables on the scenario: an ensemble of seeds, each run
//     from its own packed state, averaged over [equilibrate, duration]: kT
//     per species, wall pressure, g(r) of the big discs;
//   segregation (only at the settings asked for, --segregation): the order
//     parameters (old and order_cg) and the stripe counts (m* and the
//     real-space count) after a fixed time (100 s), over an ensemble of seeds.
// The recommendation is given for all observables at once and per group
// (contact-level, statistical, segregation).
// Errors are taken against the converged reference (restitution and contact
// time against the law, which it meets within 2e-4): the reference backend
// at the smallest dt of its ladder (1.5e-6 s by default; its difference to
// the next rung, 3e-6 s, is reported to show that it is converged). The
// segregation errors are taken against the first --segregation setting
// instead: 100 s runs at the converged reference's dt would cost hours each.
#pragma once

#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"
#include "physics/analysis/analysis.hpp"
#include "physics/backend.hpp"

#include <array>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trayseg::accuracy {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One backend setting. backend: "reference", "box2d" or "lammps" (run as
// exported decks by app/studies/lammps_peer.hpp).
struct Setting {
  std::string backend;
  double dt = 0;                 // model time step (s)
  int velocity_iterations = 0;   // Box2D solver iterations per Step (1); 0 = not Box2D
  int substeps = 0;              // Box2D b2World::Step calls per dt (1); 0 = not Box2D
  std::string label() const;     // "reference dt=6e-06", "box2d dt=0.001 it=8 sub=1"
  bool operator==(const Setting& o) const {
    return backend == o.backend && dt == o.dt && velocity_iterations == o.velocity_iterations && substeps == o.substeps;
  }
};

// The backend of a setting, for make_backend (app/driver/backend_factory.hpp)
// with a model whose dt is setting.dt: one thread, the backends' default
// options but for Box2D's velocity iterations and sub-steps. Throws
// std::invalid_argument for a setting that runs out of process (LAMMPS).
BackendSpec backend_spec(const Setting& s);

// Every measurement advances its backend through a Simulation
// (app/driver/simulation.hpp) with the guard of `trayseg run`: a run the
// guard stops is a measured result, unmeasured (NaN) with the driver's
// message (Outcome::message, the text `trayseg run` prints) as its failure.

// ---- deterministic observables ------------------------------------------

// The isolated set-ups use the paper's nominal diameters: 1 cm (big), 0.7 cm (small).
double case_diameter(int species);
// Appends a disc of `species` (case_diameter) at (x, y) cm with velocity (vx, vy) cm/s.
void push_case_disc(DiscState& d, int species, double x, double y, double vx, double vy);

// A head-on collision: species a against species b (b = -1: the wall y = 0)
// at relative impact speed v (cm/s).
struct CollisionCase {
  int a = 0, b = 0;
  double speed = 0;  // cm/s
  std::string name() const;  // "big-small@10"
};
std::vector<CollisionCase> collision_cases();  // 5 pair types x {0.1, 1, 10, 100, 200} cm/s

struct Collision {
  double e = kNaN;   // restitution from the velocities after the contact (1)
  double tc = kNaN;  // contact time from the overlap zero crossings, interpolated (s); 0 if the
                     // velocities reverse without any overlap (impulse solvers); NaN if no separation
  double start_phase = kNaN;  // where within its step the contact began: t_in / dt - floor(t_in / dt),
                              // in [0, 1) (1); NaN if it never touched
};
// Drag, drive and noise off. The surfaces start 0.01 cm + phase x speed x dt
// apart (phase in [0, 1): it moves the contact's start by that fraction of a
// step), less the whole steps of free flight beyond the last two (the same
// contact, started closer: the approach is exact free flight). A run the
// guard stops leaves e and tc NaN and its message in *failure (if given).
Collision measure_collision(const Setting& s, const CollisionCase& c, std::string* failure = nullptr,
                            double phase = 0.0);

// The contact-start phases of a scan: k / n, k = 0..n-1 (1).
std::vector<double> contact_phases(int n);

// One case measured at every phase of contact_phases(phases), and at the two
// phases that start the contact 1e-4 of a step after and before a step
// boundary (e jumps there: the dashpot force switches on at once, and the
// band of phases between that jump and the one where the contact's end
// crosses a step can be narrower than 1 / phases), against the law (e_law =
// Model::restitution, t_c,law = the pair's contact_time, which the linear
// spring-dashpot meets exactly at dt -> 0).
struct PhaseScan {
  int phases = 0;          // phases measured: phases + 2 (1)
  int unmeasured = 0;      // of them, runs the guard stopped or that never separated (1)
  double e_worst = kNaN;   // max over phases of |e / e_law - 1| (1); NaN if any phase is unmeasured
  double e_mean = kNaN;    // mean over phases of |e / e_law - 1| (1)
  double e_min = kNaN, e_max = kNaN;  // range of e over the phases (1)
  double worst_phase = kNaN;          // the phase argument of e_worst (1)
  double tc_worst = kNaN;  // max over phases of |t_c / t_c,law - 1| (1)
  double tc_mean = kNaN;   // mean over phases of |t_c / t_c,law - 1| (1)
  std::vector<double> start_phase;  // measured start phase of each contact, in scan order, the two
                                    // edge phases last (1)
};
PhaseScan scan_collision(const Setting& s, const CollisionCase& c, int phases, std::string* failure = nullptr);

struct FreeDisc {
  double v_amp = kNaN, v_lag = kNaN;  // velocity amplitude (cm/s), lag behind v_tray (rad)
  double x_amp = kNaN, x_lag = kNaN;  // displacement amplitude (cm), lag of x behind -cos(w t) (rad)
};
// One disc of `species` on the driven tray (no noise), started on its steady
// trajectory (eq. 5), fitted over `periods` drive periods with samples every
// step up to 400 per period. A run the guard stops: all NaN, *failure as above.
FreeDisc measure_free_disc(const Setting& s, int species, int periods = 4, std::string* failure = nullptr);

// A disc of `species` (D fixed: 1 or 0.7 cm) at 10 cm/s hitting two touching
// discs of the same species in a line along x; returns the three final x
// velocities in units of the impact speed (striker first).
struct ChainCase {
  int species = 0;
  std::string name() const;  // "chain-big"
};
std::vector<ChainCase> chain_cases();  // big and small
// A run the guard stops: all NaN, *failure as above.
std::array<double, 3> measure_chain(const Setting& s, const ChainCase& c, std::string* failure = nullptr);

// Least-squares fit of y = a sin(w t) + b cos(w t) + c: amplitude sqrt(a^2 +
// b^2) and lag phi with y - c = A sin(w t - phi).
struct Sinusoid {
  double amplitude = 0, lag = 0;  // (unit of y), (rad)
};
Sinusoid fit_sinusoid(const std::vector<double>& t, const std::vector<double>& y, double w);

struct Deterministic {
  std::array<FreeDisc, kSpeciesCount> free{};   // [0] big, [1] small
  std::vector<Collision> collisions;            // in collision_cases() order, at phase 0
  std::vector<PhaseScan> scans;                 // in collision_cases() order; empty: not scanned
  std::vector<std::array<double, 3>> chains;    // in chain_cases() order
  std::vector<std::string> failures;            // "<case>: <the driver's message>" of each case the guard stopped
};
// phases > 0: each collision case is also scanned over that many contact-start phases.
Deterministic measure_deterministic(const Setting& s, int phases = 0);

// ---- statistical observables ---------------------------------------------

struct StatOptions {
  int seeds = 4;              // ensemble size (runs, seeds 1..seeds) (1)
  double duration = 1.5;      // simulated time of each run (s)
  double equilibrate = 0.5;   // start of the averaging window (s)
  double sample_interval = 0.05;  // time between kT and g(r) samples (s)
};

// One run's time averages.
struct StatRun {
  std::array<double, kSpeciesCount> kT{};  // species_kinetics().kT averaged over samples (erg)
  double pressure = kNaN;     // (wall_force_bottom + wall_force_top) / (2 Lx), time-averaged (dyn/cm)
  PairCorrelation gr;         // big-disc g(r) summed over samples
  bool ok = true;             // the run completed: the guard did not stop it
  std::string failure;        // why not: the driver's message (as `trayseg run` prints it)
};
// `guard`: the scene's limits (guard_limits(init.max_overlap), as `trayseg run`'s).
StatRun measure_stat_run(const Setting& s, const Model& scene, const DiscState& init, const StatOptions& o,
                         const GuardLimits& guard = guard_limits(0.0));

// Ensemble mean and standard error over the runs (only runs that are ok).
struct Statistical {
  int runs = 0;                                // ok runs
  int failed = 0;                              // runs that were not ok
  std::array<double, kSpeciesCount> kT{}, kT_se{};  // erg
  double pressure = kNaN, pressure_se = kNaN;  // dyn/cm
  std::vector<double> r, g, g_se;              // big-disc g(r): bin centres (cm), mean, standard error over runs
};
Statistical ensemble(const std::vector<StatRun>& runs);

// ---- segregation after a fixed time ------------------------------------------

struct SegregationStage {
  std::vector<std::string> settings;  // parse_setting specs; empty: the stage is off; the first is the baseline
  int seeds = 8;                      // ensemble size (runs) (1)
  int first_seed = 1;                 // seeds first_seed .. first_seed + seeds - 1 (1)
  double duration = 100.0;            // simulated time of each run, measured at its end (s)
};

// "reference:6e-6", "box2d:1e-3:8:1" (dt in s, velocity iterations, sub-steps).
// Throws std::invalid_argument naming what is allowed.
Setting parse_setting(const std::string& spec);

// One run's end state: segregation_order().order and stripe_pattern().m_star
// (the definitions of trayseg sweep's ensemble.csv), coarse_segregation().order
// and stripe_profile().count (analyze's order_cg and stripe_count_rs).
struct SegregationRun {
  double order = kNaN;     // (1)
  double order_cg = kNaN;  // (1)
  int m_star = 0;          // stripe pairs along x, from S(k_x) (1)
  int stripes = 0;         // big-rich bands along x, real space (stripe pairs)
  double wall_s = kNaN;  // wall time of the run (s)
  bool ok = true;       // the run completed: the guard did not stop it
  std::string failure;  // why not: the driver's message
};
// `init` is the seed's packed state and scene.seed keys the noise.
SegregationRun measure_segregation_run(const Setting& s, const Model& scene, const DiscState& init, double duration,
                                       const GuardLimits& guard = guard_limits(0.0));

struct SegregationEnsemble {
  int runs = 0, failed = 0;                  // ok runs, runs that were not ok
  double order = kNaN, order_se = kNaN, order_sd = kNaN;  // mean, standard error, sd over the ok runs (1)
  double order_cg = kNaN, order_cg_se = kNaN, order_cg_sd = kNaN;  // (1)
  double m_star = kNaN, m_star_se = kNaN, m_star_sd = kNaN;        // (stripe pairs)
  double stripes = kNaN, stripes_se = kNaN, stripes_sd = kNaN;     // (stripe pairs)
  double wall_s = kNaN;                      // mean wall time of the ok runs (s)
};
SegregationEnsemble segregation_ensemble(const std::vector<SegregationRun>& runs);

// ---- cost -----------------------------------------------------------------

struct Cost {
  double particle_steps_per_s = kNaN;  // moving discs x steps / wall s (1/s)
  double wall_per_sim_s = kNaN;        // wall seconds per simulated second (1)
  bool stable = true;                  // the timed run completed: the guard did not stop it
  std::string failure;                 // why not: the driver's message
};
// Times `setting` from `warm` (a state past its first contacts) for about
// `seconds` of wall time, one thread; a run the guard stops is timed up to
// where it stopped.
Cost measure_cost(const Setting& s, const Model& scene, const DiscState& warm, double seconds,
                  const GuardLimits& guard = guard_limits(0.0));

// ---- errors, rows, Pareto front ----------------------------------------------

// The observables of the report, in this order. Their errors are:
//   free_amplitude: max over both species and v, x of |A - A_ref| / A_ref (1)
//   free_phase:     max over both species and v, x of |lag - lag_ref| (rad)
//   restitution:    max over collision_cases and their contact-start phases
//                   (PhaseScan::e_worst) of |e / e_law - 1| (1); a row
//                   without a scan (LAMMPS): over its one phase per case
//   contact_time:   the same for |t_c / t_c,law - 1| (1)
//   chain:          max over chains and discs of |v - v_ref| / v_impact (1)
//   kT_big, kT_small, wall_pressure: |mean - mean_ref| / mean_ref (1),
//                   error bar sqrt(se^2 + se_ref^2) / mean_ref
//   gr_distance:    sqrt(sum (g - g_ref)^2 / sum g_ref^2) over the bins (1),
//                   error bar: the same with g - g_ref replaced by the
//                   combined standard error (the distance noise alone gives)
//   segregation_order: |mean - mean_base| of the order parameter (1),
//   segregation_order_cg: the same of order_cg (1),
//   stripe_count:   |mean - mean_base| of m* (stripe pairs), and
//   stripe_count_rs: the same of the real-space count (stripe pairs), all
//                   against the segregation baseline, error bar
//                   sqrt(se^2 + se_base^2)
enum Observable { kFreeAmplitude, kFreePhase, kRestitution, kContactTime, kChain, kKTBig, kKTSmall,
                  kWallPressure, kGrDistance, kSegregationOrder, kSegregationOrderCg, kStripeCount,
                  kStripeCountRs, kObservableCount };
const char* observable_name(int o);
// What a user measures, in three groups, each with its own recommendation:
// contact-level (free disc, restitution, contact time, chains), statistical
// (kT, wall pressure, g(r)) and segregation (both order parameters, both
// stripe counts).
enum ObservableGroup { kContactGroup, kStatisticalGroup, kSegregationGroup, kGroupCount };
const char* group_name(int g);  // "contact", "statistical", "segregation"
int group_of(int o);            // the ObservableGroup of observable o
// True for the observables measured only at chosen settings (segregation):
// recommend() judges them only where they were measured.
bool measured_at_chosen_settings(int o);
// Tolerances of the recommendation, per observable (same units as the error).
std::array<double, kObservableCount> default_tolerances();

// One setting's measured values, the input of make_row; stat may be absent.
struct Measurement {
  Setting setting;
  Cost cost;
  Deterministic det;
  std::optional<Statistical> stat;
  std::optional<SegregationEnsemble> seg;
};

struct AccuracyRow {
  Setting setting;
  Cost cost;
  std::array<double, kObservableCount> error{};      // NaN: not measured
  bool phase_scanned = false;          // restitution and contact_time are worst cases over a phase scan
  double restitution_mean = kNaN;      // mean over cases and phases of |e / e_law - 1| (1)
  double contact_time_mean = kNaN;     // mean over cases and phases of |t_c / t_c,law - 1| (1)
  std::array<double, kObservableCount> error_bar{};  // 0 for deterministic observables
  std::array<bool, kObservableCount> pareto{};       // on its backend's Pareto front for this observable
};

// Errors of `m` against the converged reference `ref` (restitution and
// contact time: against the law), for any backend, and its segregation
// errors against `seg_base` (the first --segregation setting) where both
// were measured.
AccuracyRow make_row(const Measurement& m, const Measurement& ref, const Measurement* seg_base = nullptr);

// Pareto front of (cost, error) points, lower is better in both: true for
// the points no other point dominates (cost' <= cost and error' <= error,
// one of them strictly). Points with a NaN coordinate are never on it.
std::vector<bool> pareto_front(const std::vector<std::pair<double, double>>& cost_error);

// Marks AccuracyRow::pareto per backend and observable, cost = wall_per_sim_s.
void mark_pareto(std::vector<AccuracyRow>& rows);

// The cheapest stable row of `backend` whose every measured error is below
// its tolerance; if none, the cheapest among those failing the fewest
// observables (failed lists them). Observables that no row of the backend
// measured are not judged, and those measured_at_chosen_settings only in
// the rows that have them. Returns -1 if the backend has no row.
// group >= 0 (an ObservableGroup): only that group's observables are
// judged (-1 if no row of the backend measured any of them), and for the
// segregation group only the rows that measured it are candidates. Rows are
// judged on judged_error.
// The error row i is judged on for observable o: its own, but for the
// contact-level observables the largest of its own and those of the stable
// rows of its backend with the same iterations and sub-steps at a smaller
// dt. They are deterministic, and their worst case over the phases is not
// monotonic in dt (it depends on where in a step the contact's end falls:
// the reference's restitution is 1.08% at 2e-5 s and 0.97% at 2.5e-5 s), so
// a dt passes only if every smaller dt of the ladder passes too.
double judged_error(const std::vector<AccuracyRow>& rows, std::size_t i, int o);
struct Recommendation {
  int row = -1;
  std::vector<int> failed;  // observables above tolerance or not measured
};
Recommendation recommend(const std::vector<AccuracyRow>& rows, const std::string& backend,
                         const std::array<double, kObservableCount>& tol, int group = -1);

// ---- the command ------------------------------------------------------------

struct AccuracyOptions {
  std::string scenario = "scenarios/stripes.toml";  // scene of the cost and statistical parts
  std::string out;                                   // output folder ("" = runs/accuracy)
  std::vector<std::string> overrides;                // key=value for the scenario
  std::vector<double> reference_dt{1.5e-6, 3e-6, 6e-6, 1.2e-5, 1.5e-5, 2e-5, 2.5e-5, 5e-5, 1e-4, 2e-4, 4e-4};  // s; the smallest is the converged reference
  std::vector<double> box2d_dt{1e-4, 2.5e-4, 5e-4, 1e-3, 2e-3, 4e-3};  // s
  std::vector<int> box2d_iterations{2, 8};          // velocity iterations (1)
  std::vector<int> box2d_substeps{1, 4};            // sub-steps per dt (1)
  std::vector<double> lammps_dt{6e-6};              // s; LAMMPS peer rows (app/studies/lammps_peer.hpp)
  int phases = 100;            // contact-start phases per collision case (1); the LAMMPS rows have one
  bool lammps = true;          // false: no LAMMPS rows; true without `lmp` installed: a warning, no rows
  double cost_seconds = 1.0;   // wall time of each cost measurement (s)
  StatOptions stat;
  bool statistical = true;     // false: skip the statistical part
  SegregationStage segregation;  // off unless settings are given
  int jobs = 2;                // measurements at once, one thread each (1)
  bool force = false;          // write into a non-empty folder
  bool progress = true;        // progress lines on stderr
};

// Writes speed_vs_error.csv, speed_vs_error.png (+ .gp), speed_vs_error.md,
// measurements.csv, phase_scan.csv (one row per setting and collision case)
// and, with the segregation stage, segregation.csv (one row per setting and
// seed) into the folder. Exit codes as app/driver/run.hpp.
int accuracy_command(const AccuracyOptions& o);

}  // namespace trayseg::accuracy
