// trayseg: granular mixtures on a horizontally oscillating tray.
#include "bench.hpp"
#include "run.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"trayseg: discs on a horizontally oscillating tray (cgs units)"};
  app.require_subcommand(1);

  trayseg::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario: dumps, series.csv, summary.json");
  run_cmd->add_option("scenario", run.scenario, "scenario file (TOML)")->required();
  run_cmd->add_option("--out", run.out, "output folder (default runs/<scenario name>)");
  run_cmd->add_option("--set", run.overrides, "override a scenario key: key=value (repeatable)");
  run_cmd->add_option("--threads", run.threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_flag("--force", run.force, "write into a non-empty output folder");
  run_cmd->add_flag("!--no-progress", run.progress, "no progress line on stderr");

  trayseg::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "particle-steps per second on 1 and 2 threads");
  bench_cmd->add_option("scenario", bench.scenario, "scenario file (default scenarios/stripes.toml)");
  bench_cmd->add_option("--set", bench.overrides, "override a scenario key: key=value");
  bench_cmd->add_option("--threads", bench.threads, "thread counts to compare")->check(CLI::PositiveNumber);
  bench_cmd->add_option("--seconds", bench.seconds, "wall time per measurement (s)")->check(CLI::PositiveNumber);
  bench_cmd->add_option("--rounds", bench.rounds, "alternating rounds, best kept")->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints usage errors; bad command lines are bad input (exit 2).
    const int code = app.exit(e);
    return code == 0 ? 0 : trayseg::kExitBadInput;
  }
  if (*run_cmd) return trayseg::run_command(run);
  if (*bench_cmd) return trayseg::bench_command(bench);
  return trayseg::kExitBadInput;
}
