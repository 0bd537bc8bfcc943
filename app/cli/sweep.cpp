// `trayseg sweep`: Fig. 1's phase diagram (app/studies/sweep.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/sweep.hpp"

#include <filesystem>
#include <memory>

namespace trayseg::cli {

Subcommand add_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* c = app.add_subcommand(
      "sweep", "a grid of scenario overrides, one run per point, classified M/LS/CS/G: "
               "phase_diagram.csv, phase_diagram.png (resumable)");
  c->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  c->add_option("--grid", o->grid, "an axis: key=v1,v2,... (repeatable; the first is horizontal)")->required();
  add_out_option(c, o->out, "output folder (default runs/sweep_<scenario name>); "
                                 "the same command on the same folder resumes");
  c->add_option("--from", o->from,
                "a completed sweep's folder: each point continues that sweep's point with the same grid "
                "values from its last frame (give another --set run.seed)");
  c->add_option("--set", o->overrides, "override a scenario key for every point: key=value");
  c->add_option("--jobs", o->jobs, "runs at once, one thread each (0 = all cores)")->check(int_range(0, 1024));
  c->add_flag("--video", o->video, "a video.mp4 per point (default: none)");
  c->add_option("--window", o->window, "classification window at the end of each run (s)")
      ->check(positive_real())->capture_default_str();
  c->add_option("--stationary-window", o->stationary_window,
                "shortest stationary stretch at a run's end (s): phase_diagram.csv's stationary column")
      ->check(positive_real())->capture_default_str();
  off_flag(c, "--no-progress", o->progress, "no progress lines on stderr");
  c->add_flag("--no-run", o->no_run,
              "start no run: write phase_diagram.csv and .png from the points completed so far (the others "
              "are listed with their status), e.g. while the sweep runs");
  // Each point is a `trayseg run` of this very binary.
  return {c, [o] { return sweep_command(*o, std::filesystem::read_symlink("/proc/self/exe").string()); }};
}

}  // namespace trayseg::cli
