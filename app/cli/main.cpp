// trayseg: granular mixtures on a horizontally oscillating tray. Each
// subcommand registers itself from its own file (app/cli/commands.hpp).
#include "app/cli/commands.hpp"
#include "app/driver/run.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"trayseg: discs on a horizontally oscillating tray (cgs units)"};
  app.require_subcommand(1);
  const std::vector<trayseg::cli::Subcommand> commands = trayseg::cli::add_all(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints usage errors; bad command lines are bad input (exit 2).
    const int code = app.exit(e);
    return code == 0 ? 0 : trayseg::kExitBadInput;
  }
  for (const auto& c : commands)
    if (*c.app) return c.run();
  return trayseg::kExitBadInput;
}
