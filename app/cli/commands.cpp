#include "app/cli/commands.hpp"

#include "app/driver/run.hpp"

#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <string>

namespace trayseg::cli {

namespace {

// An exception that escapes a worker thread (or a noexcept function) ends
// the program through std::terminate: say what it was and exit 1 instead of
// aborting (exit 134, a core dump and no word).
[[noreturn]] void on_terminate() {
  std::string what = "an unknown error";
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc& b) {
      what = std::string("out of memory (") + b.what() +
             "): the scenario or the options ask for more memory than this machine can give";
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
  }
  std::cerr << "error: " << what << " (in a worker thread; the outputs are partial)\n";
  std::_Exit(kExitFailure);
}

}  // namespace

int run_subcommand(const Subcommand& c) {
  std::set_terminate(on_terminate);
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
