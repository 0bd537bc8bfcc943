// `trayseg run`: a scenario to a folder of outputs.
#pragma once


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
// reference backend (Box2D: see physics/box2d/box2d_checkpoint.cpp, save()). The resumed part
// writes its video to video_part<k>.mp4 (k = 2, 3, ...), starting at the
// checkpoint; video.mp4 stays as the first part wrote it. Exit codes as run;
// a checkpoint that is refused is bad input (2), with the previous one
// offered when it is intact.
int resume_command(const ResumeOptions& options);

}  // namespace trayseg
