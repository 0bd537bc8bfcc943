// The subcommands of `trayseg`: each one registers its options on the CLI11
// app (app/cli/<name>.cpp) and returns what to run once the command line
// chose it. The option structs belong to the commands (RunOptions in
// app/driver/run.hpp, SweepOptions in app/studies/sweep.hpp, ...); a
// Subcommand owns the one it fills.
#pragma once

#include <functional>
#include <vector>

namespace CLI {
class App;
}

namespace trayseg::cli {

struct Subcommand {
  CLI::App* app = nullptr;  // the subcommand's node: true when the command line chose it
  std::function<int()> run; // runs it: exit code 0, 1 (failure) or 2 (bad input)
};

Subcommand add_run(CLI::App& app);
Subcommand add_render(CLI::App& app);
Subcommand add_resume(CLI::App& app);
Subcommand add_bench(CLI::App& app);
Subcommand add_compare(CLI::App& app);
Subcommand add_export_lammps(CLI::App& app);
Subcommand add_depletion(CLI::App& app);
Subcommand add_sweep(CLI::App& app);
Subcommand add_analyze(CLI::App& app);
Subcommand add_accuracy(CLI::App& app);
Subcommand add_stability(CLI::App& app);

// Runs the chosen subcommand. An exception it lets through (std::bad_alloc
// when memory runs out, any other std::exception, anything else) ends with a
// message on stderr, "error: ..." naming it, and exit 1, never an abort.
int run_subcommand(const Subcommand& c);

// All of them, in the order `trayseg --help` lists them.
std::vector<Subcommand> add_all(CLI::App& app);

}  // namespace trayseg::cli
