// `trayseg bench` (app/studies/bench.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/bench.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_bench(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  auto* c = app.add_subcommand("bench", "particle-steps per second on 1 and 2 threads");
  c->add_option("scenario", o->scenario, "scenario file (default scenarios/stripes.toml)");
  c->add_option("--set", o->overrides, "override a scenario key: key=value");
  c->add_option("--threads", o->threads, "thread counts to compare")->check(positive_int())->capture_default_str();
  c->add_option("--seconds", o->seconds, "wall time per measurement (s)")->check(positive_real())->capture_default_str();
  c->add_option("--rounds", o->rounds, "alternating rounds, best kept")->check(positive_int())->capture_default_str();
  off_flag(c, "--no-per-core", o->per_core, "skip the single-thread runs pinned to each core");
  c->add_option("--scale", o->scale,
                "also the tray's Lx and Ly times sqrt(F) at the same area fractions (F times the discs), "
                "e.g. 1,16,100: particle-steps/s on one thread, cost per particle-step against the smallest, "
                "memory per disc, packing time")
      ->delimiter(',')
      ->check(positive_real());
  c->add_option("--scale-warmup", o->scale_warmup, "simulated time before the --scale sizes are measured (s)")
      ->check(positive_real())
      ->capture_default_str();
  c->add_flag("--box2d-glue", o->box2d_glue,
              "also the Box2D backend's own work (drag, noise, seam) against bare b2World::Steps of the same bodies");
  c->add_option("--json", o->json, "write every figure to this JSON file");
  c->add_flag("--lammps", o->lammps,
              "also Debian's LAMMPS (lmp, or $TRAYSEG_LMP) on the same scene from the same state, one process "
              "alternated with one reference thread on the same core, round by round");
  return {c, [o] { return bench_command(*o); }};
}

}  // namespace trayseg::cli
