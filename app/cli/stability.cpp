// `trayseg stability`: the hard cases of both backends as a report
// (app/studies/stability.hpp, docs/stability.md).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/stability.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_stability(CLI::App& app) {
  auto o = std::make_shared<stability::Options>();
  auto* c = app.add_subcommand(
      "stability", "hard cases (dense, glassy, 200 cm/s impacts, squeezes, seam corners, dt at the limits, "
                   "overlapping input, a mid-run change) on both backends: stability.md and .csv "
                   "(25 rows in about 3 min on an idle 2-core machine)");
  add_out_option(c, o->out, "output folder (default runs/stability)");
  c->add_option("--only", o->only, "only the cases whose name contains one of these comma-separated parts "
                                   "(a part in no name is refused, with the list of names)");
  c->add_option("--jobs", o->jobs, "cases at once, one thread each")->capture_default_str();
  c->add_flag("--quick", o->quick, "every case 5x shorter (the packing of the dense starts is not)");
  c->add_flag("--force", o->force, "write into a non-empty output folder");
  off_flag(c, "--no-progress", o->progress, "no progress lines on stderr");
  return {c, [o] { return stability::stability_command(*o); }};
}

}  // namespace trayseg::cli
