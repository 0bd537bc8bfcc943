#include "app/cli/commands.hpp"

namespace trayseg::cli {

std::vector<Subcommand> add_all(CLI::App& app) {
  return {add_run(app),       add_render(app),   add_resume(app),   add_bench(app),
          add_compare(app),   add_export_lammps(app), add_depletion(app), add_sweep(app),
          add_analyze(app),   add_accuracy(app), add_stability(app)};
}

}  // namespace trayseg::cli
