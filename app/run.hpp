// `trayseg run`: a scenario to a folder of outputs.
#pragma once

#include "backend.hpp"
#include "renderer.hpp"
#include "scenario.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace trayseg {

// Exit codes of the command line.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // the run itself failed (NaN, I/O error)
constexpr int kExitBadInput = 2;  // the input was refused before any work started

struct RunOptions {
  std::string scenario;               // scenario file
  std::string out;                    // output folder ("" = runs/<scenario name>)
  std::vector<std::string> overrides; // key=value
  int threads = 0;                    // 0 = all cores
  bool force = false;                 // allow writing into a non-empty folder
  bool progress = true;               // progress line on stderr
  bool video = true;                  // write video.mp4 and the snapshots
};

// Frame options from the scenario's [video] keys.
RenderOptions render_options(const Scenario& s);

// Physics backend selected by the scenario; throws ScenarioError if it is unknown.
std::unique_ptr<Backend> make_backend(const Scenario& s, const DiscState& init, int threads);

int resolve_threads(int requested);

// Library versions as "name": "version" pairs, for summary.json.
std::vector<std::pair<std::string, std::string>> library_versions();

// The first step of every command that writes a run folder: load and check
// the scenario (warnings to stderr) and refuse an output folder that is not
// empty unless `force`. Throws ScenarioError.
Scenario load_for_output(const std::string& file, const std::vector<std::string>& overrides,
                         const std::filesystem::path& out, bool force);

int run_command(const RunOptions& options);

}  // namespace trayseg
