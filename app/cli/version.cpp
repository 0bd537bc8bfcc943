#include "app/cli/version.hpp"

#include "app/io/checkpoint.hpp"
#include "app/io/summary.hpp"

#include <CLI/CLI.hpp>

namespace trayseg::cli {

std::string version_text() {
  std::string t = std::string("trayseg ") + trayseg_version();
  for (const auto& [name, version] : library_versions()) t += "\n  " + name + " " + version;
  return t;
}

void add_version_flag(CLI::App& app) {
  app.set_version_flag("--version", [] { return version_text(); },
                       "print the version of trayseg and of its libraries, and exit");
}

}  // namespace trayseg::cli
