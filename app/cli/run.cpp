// `trayseg run` (app/driver/run.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/driver/run.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_run(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  auto* c = app.add_subcommand("run", "run a scenario: dumps, series.csv, summary.json");
  c->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  add_out_option(c, o->out, "output folder (default runs/<scenario name>)");
  c->add_option("--set", o->overrides, "override a scenario key: key=value (repeatable)");
  c->add_option("--threads", o->threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(int_range(0, 1024));
  c->add_flag("--force", o->force, "write into a non-empty output folder");
  off_flag(c, "--no-progress", o->progress, "no progress line on stderr");
  off_flag(c, "--no-video", o->video, "no video.mp4 and no PNG snapshots");
  return {c, [o] { return run_command(*o); }};
}

}  // namespace trayseg::cli
