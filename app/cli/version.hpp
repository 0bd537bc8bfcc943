// `trayseg --version`: the program's version (CMake's PROJECT_VERSION) and
// the libraries' (app/io/summary.hpp, library_versions).
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace trayseg::cli {

// "trayseg <version>" and one "  <library> <version>" line per library.
std::string version_text();

// Adds --version to `app`: prints version_text() on stdout, exit 0.
void add_version_flag(CLI::App& app);

}  // namespace trayseg::cli
