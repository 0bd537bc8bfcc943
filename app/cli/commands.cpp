#include "app/cli/commands.hpp"

#include "app/driver/run.hpp"

#include <exception>
#include <iostream>
#include <new>

namespace trayseg::cli {

int run_subcommand(const Subcommand& c) {
  try {
    return c.run();
  } catch (const std::bad_alloc& e) {
    std::cerr << "error: out of memory (" << e.what()
              << "): the scenario or the options ask for more memory than this machine can give\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "error: an unknown exception ended the command\n";
  }
  return kExitFailure;
}

std::vector<Subcommand> add_all(CLI::App& app) {
  return {add_run(app),       add_render(app),   add_resume(app),   add_bench(app),
          add_compare(app),   add_export_lammps(app), add_depletion(app), add_sweep(app),
          add_analyze(app),   add_accuracy(app), add_stability(app)};
}

}  // namespace trayseg::cli
