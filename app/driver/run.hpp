// `trayseg run`: a scenario to a folder of outputs.
#pragma once

#include "physics/backend.hpp"
#include "app/driver/guard.hpp"
#include "render/renderer.hpp"
#include "app/io/scenario.hpp"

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
  int threads = 0;                    // worker threads (threads; 0 = all cores)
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
// Its folder check alone, for commands without a scenario file: a non-empty
// folder needs `force`, a file is never one, and a folder that cannot be
// made (a missing or read-only parent) is refused. Throws ScenarioError.
void check_output_folder(const std::filesystem::path& out, bool force);

// Refuses (ScenarioError naming the scenario, and init.file if it gave the
// state) an initial state that the run's guard would stop at once: not
// finite, outside the tray, too fast (app/driver/guard.hpp). Every command that
// builds backends from a scenario calls it first.
void check_initial_state(const Scenario& s, const DiscState& init, const std::string& backend);
// The same refusal for a trip found otherwise (the backend's overlap check).
[[noreturn]] void refuse_initial_state(const Scenario& s, const DiscState& init, const std::string& backend,
                                       GuardTrip trip);

// Runs write checkpoint.bin every checkpoint.interval seconds of wall time
// (app/io/checkpoint.hpp), and on SIGINT/SIGTERM: the first signal finishes the
// current chunk of steps (at most ~0.2 s of wall time), writes a checkpoint,
// closes the video so that it plays and summary.json with "interrupted": true,
// and exits 128 + the signal (130, 143); a second signal exits at once. A
// state that fails the guard (app/driver/guard.hpp) stops the run with exit 1,
// summary.json status "failed", the checkpoint of the last good state and
// failure_state.lammpstrj.
int run_command(const RunOptions& options);

struct ResumeOptions {
  std::string dir;         // run folder
  std::string checkpoint;  // checkpoint file ("" = DIR/checkpoint.bin)
  int threads = 0;         // worker threads (threads; 0 = all cores)
  bool progress = true;    // progress line on stderr
  bool video = true;       // false: no video for the resumed part
};

// `trayseg resume DIR`: continues a run from its checkpoint. dump.lammpstrj
// and series.csv are cut back to their length at the checkpoint (after
// checking that they still begin with what the run wrote) and continued, so
// that they equal those of an uninterrupted run byte for byte with the
// reference backend (Box2D: see box2d_backend.cpp, save()). The resumed part
// writes its video to video_part<k>.mp4 (k = 2, 3, ...), starting at the
// checkpoint; video.mp4 stays as the first part wrote it. Exit codes as run;
// a checkpoint that is refused is bad input (2), with the previous one
// offered when it is intact.
int resume_command(const ResumeOptions& options);

}  // namespace trayseg
