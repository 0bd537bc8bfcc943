// `trayseg export-lammps`: the scenario as a LAMMPS deck
// (app/studies/export_lammps.hpp, docs/lammps.md).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/studies/export_lammps.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_export_lammps(CLI::App& app) {
  auto o = std::make_shared<ExportLammpsOptions>();
  auto* c = app.add_subcommand(
      "export-lammps", "write the scenario as a LAMMPS run: in.trayseg, data.trayseg, run.sh "
                       "(its dump.lammpstrj and series.csv read back with trayseg render)");
  c->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  add_out_option(c, o->out, "output folder (default runs/lammps_<scenario name>)");
  c->add_option("--set", o->overrides, "override a scenario key: key=value (repeatable)");
  c->add_flag("--force", o->force, "write into a non-empty output folder");
  return {c, [o] { return export_lammps_command(*o); }};
}

}  // namespace trayseg::cli
