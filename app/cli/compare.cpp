// `trayseg compare` (app/studies/compare.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/compare.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_compare(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  auto* c = app.add_subcommand(
      "compare", "run the reference and Box2D from one initial state and seed: compare.csv, compare.json, "
                 "compare.mp4, compare.png (gnuplot; compare.gp redraws it). Default: each backend at its own "
                 "step, the reference at run.dt (at most 2.5e-5 s, the full accuracy report's step, else "
                 "refused), Box2D at box2d.dt or its automatic step, sampled at common times; their noise histories differ, so "
                 "the per-disc position difference is no measure of the dynamics. --same-step: both at one "
                 "step (Box2D's, at most half the reference's stability limit; run.dt is not used), one noise "
                 "history: the decorrelation time and compare_overlay.mp4. compare.json \"mode\" says which ran");
  c->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  add_out_option(c, o->out, "output folder (default runs/compare_<scenario name>)");
  c->add_option("--set", o->overrides, "override a scenario key for both backends: key=value (repeatable)");
  c->add_flag("--same-step", o->same_step,
              "both backends at one step, one noise history (the decorrelation study); the reference runs "
              "at Box2D's step (capped), usually above its 2.5e-5 s ceiling");
  c->add_option("--threshold", o->threshold,
                "--same-step: decorrelation at this mean position difference in units of D_b (default 0.5)")
      ->check(positive_real());
  c->add_option("--overlay-speedup", o->overlay_speedup,
                "--same-step: simulated seconds per second of compare_overlay.mp4 (default 0.25)")
      ->check(positive_real());
  c->add_flag("--force", o->force, "write into a non-empty output folder");
  off_flag(c, "--no-progress", o->progress, "no progress line on stderr");
  off_flag(c, "--no-video", o->video, "no compare.mp4 (nor compare_overlay.mp4)");
  return {c, [o] { return compare_command(*o); }};
}

}  // namespace trayseg::cli
