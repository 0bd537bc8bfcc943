// `trayseg compare` (app/studies/compare.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/compare.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_compare(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  auto* c = app.add_subcommand(
      "compare", "run the reference and Box2D from one initial state, same seed and time step: "
                 "compare.csv, compare.json, compare.mp4, compare_overlay.mp4, compare.png. The common step "
                 "is Box2D's (box2d.dt, or automatic from the density), at most half the reference's "
                 "stability limit; run.dt is not used; choose a smaller one with --set box2d.dt=...");
  c->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  add_out_option(c, o->out, "output folder (default runs/compare_<scenario name>)");
  c->add_option("--set", o->overrides, "override a scenario key for both backends: key=value (repeatable)");
  c->add_option("--threshold", o->threshold, "decorrelation: mean position difference in units of D_b (default 0.5)")
      ->check(positive_real());
  c->add_option("--overlay-speedup", o->overlay_speedup,
                "simulated seconds per second of compare_overlay.mp4 (default 0.25)")
      ->check(positive_real());
  c->add_flag("--force", o->force, "write into a non-empty output folder");
  off_flag(c, "--no-progress", o->progress, "no progress line on stderr");
  off_flag(c, "--no-video", o->video, "no compare.mp4 and compare_overlay.mp4");
  return {c, [o] { return compare_command(*o); }};
}

}  // namespace trayseg::cli
