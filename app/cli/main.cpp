// trayseg: granular mixtures on a horizontally oscillating tray. Each
// subcommand registers itself from its own file (app/cli/commands.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/parse.hpp"
#include "app/cli/version.hpp"
#include "app/driver/run.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"trayseg: discs on a horizontally oscillating tray (cgs units)"};
  app.require_subcommand(1);
  trayseg::cli::add_version_flag(app);
  const std::vector<trayseg::cli::Subcommand> commands = trayseg::cli::add_all(app);
  if (const auto stop = trayseg::cli::parse_command_line(app, commands, argc, argv)) return *stop;
  for (const auto& c : commands)
    if (*c.app) return trayseg::cli::run_subcommand(c);
  return trayseg::kExitBadInput;
}
