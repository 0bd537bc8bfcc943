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
  return {c, [o] { return bench_command(*o); }};
}

}  // namespace trayseg::cli
