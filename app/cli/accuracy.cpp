// `trayseg accuracy`: speed against error of the backends' settings
// (app/studies/accuracy.hpp, docs/accuracy.md).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/accuracy.hpp"

#include <memory>

namespace trayseg::cli {

namespace {

// The ensemble and segregation stages' options.
void add_stage_options(CLI::App* c, accuracy::AccuracyOptions& o) {
  c->add_option("--seeds", o.stat.seeds, "ensemble size of the statistical part")->capture_default_str();
  c->add_option("--duration", o.stat.duration, "simulated time per ensemble run (s)")->capture_default_str();
  c->add_option("--equilibrate", o.stat.equilibrate, "start of the averaging window (s)")->capture_default_str();
  c->add_option("--sample-interval", o.stat.sample_interval, "time between samples (s)")->capture_default_str();
  off_flag(c, "--no-statistical", o.statistical, "skip the ensemble part");
  c->add_option("--segregation", o.segregation.settings,
                "settings whose order parameter and stripe count after --segregation-time are measured, "
                "e.g. reference:6e-6 box2d:1e-3:8:1 (each one of the swept settings; the first is the "
                "baseline); default none: the stage is off. Each finished run is kept in "
                "OUT/segregation_runs/; the same command on the same folder reuses them and runs the rest");
  c->add_option("--segregation-seeds", o.segregation.seeds, "ensemble size of the segregation stage")
      ->capture_default_str();
  c->add_option("--segregation-first-seed", o.segregation.first_seed, "first seed of the segregation stage")
      ->capture_default_str();
  c->add_option("--segregation-time", o.segregation.duration, "simulated time of each segregation run (s)")
      ->capture_default_str();
}

}  // namespace

Subcommand add_accuracy(CLI::App& app) {
  auto o = std::make_shared<accuracy::AccuracyOptions>();
  auto* c = app.add_subcommand(
      "accuracy", "cost and error of each backend setting against a converged reference: "
                  "speed_vs_error.csv, speed_vs_error.png, speed_vs_error.md. Measured wall times of its runs "
                  "(--no-statistical alone, the defaults, the segregation stage): docs/accuracy.md");
  c->add_option("--scenario", o->scenario, "scene of the cost and statistical parts")->capture_default_str();
  add_out_option(c, o->out, "output folder (default runs/accuracy)");
  c->add_option("--set", o->overrides, "override a scenario key: key=value (repeatable)");
  c->add_option("--reference-dt", o->reference_dt, "reference time steps (s); the smallest is the converged reference")
      ->capture_default_str();
  c->add_option("--box2d-dt", o->box2d_dt, "Box2D time steps (s)")->capture_default_str();
  c->add_option("--box2d-iterations", o->box2d_iterations, "Box2D velocity iterations")->capture_default_str();
  c->add_option("--box2d-substeps", o->box2d_substeps, "Box2D sub-steps per dt")->capture_default_str();
  c->add_option("--lammps-dt", o->lammps_dt, "LAMMPS peer time steps (s), run as exported decks by lmp")
      ->capture_default_str();
  off_flag(c, "--no-lammps", o->lammps, "no LAMMPS rows");
  c->add_option("--cost-seconds", o->cost_seconds, "wall time per cost measurement (s)")->capture_default_str();
  c->add_option("--phases", o->phases,
                "contact-start phases within a step per head-on case; restitution and contact time are the "
                "worst case over them")
      ->capture_default_str();
  add_stage_options(c, *o);
  c->add_option("--jobs", o->jobs, "measurements at once, one thread each")->capture_default_str();
  c->add_flag("--force", o->force,
              "write into a non-empty output folder (one with another segregation stage: start it afresh)");
  off_flag(c, "--no-progress", o->progress, "no progress lines on stderr");
  return {c, [o] { return accuracy::accuracy_command(*o); }};
}

}  // namespace trayseg::cli
