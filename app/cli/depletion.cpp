// `trayseg depletion`: Fig. 2 (app/studies/depletion.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/depletion.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_depletion(CLI::App& app) {
  auto o = std::make_shared<DepletionOptions>();
  auto* c = app.add_subcommand(
      "depletion", "Fig. 2: two fixed big discs at surface gap r in small discs; mean force F(r) and "
                   "potential V(r)/kT: depletion.csv, depletion.json, depletion.png");
  c->add_option("scenario", o->scenario, "scenario file (TOML), e.g. scenarios/depletion.toml")->required();
  add_out_option(c, o->out, "output folder (default runs/depletion_<scenario name>)");
  c->add_option("--set", o->overrides, "override a scenario key: key=value (repeatable)");
  c->add_option("--gaps", o->gaps, "surface gaps (cm): first:step:last or a comma list")->capture_default_str();
  c->add_option("--equilibrate", o->equilibrate, "time before averaging, per gap (s)")->capture_default_str();
  c->add_option("--blocks", o->blocks, "blocks of the average (error bars)")->capture_default_str();
  c->add_option("--threads", o->threads, "gaps run at once (0 = all cores)")->check(int_range(0, 1024));
  c->add_flag("--force", o->force, "write into a non-empty output folder");
  off_flag(c, "--no-progress", o->progress, "no progress lines on stderr");
  return {c, [o] { return depletion_command(*o); }};
}

}  // namespace trayseg::cli
