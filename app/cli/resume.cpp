// `trayseg resume`: continue a run from its checkpoint (app/driver/run.hpp,
// app/io/checkpoint.hpp).
#include "app/cli/commands.hpp"
#include "app/cli/option_checks.hpp"
#include "app/driver/run.hpp"

#include <memory>

namespace trayseg::cli {

Subcommand add_resume(CLI::App& app) {
  auto o = std::make_shared<ResumeOptions>();
  auto* c = app.add_subcommand(
      "resume", "continue an interrupted run from DIR/checkpoint.bin: dump.lammpstrj and series.csv are "
                "continued, the video goes to video_part<k>.mp4");
  c->add_option("dir", o->dir, "run folder")->required();
  c->add_option("--checkpoint", o->checkpoint,
                "checkpoint file (default DIR/checkpoint.bin; DIR/checkpoint.prev.bin is the one before)");
  c->add_option("--threads", o->threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(int_range(0, 1024));
  off_flag(c, "--no-progress", o->progress, "no progress line on stderr");
  off_flag(c, "--no-video", o->video, "no video for the resumed part");
  return {c, [o] { return resume_command(*o); }};
}

}  // namespace trayseg::cli
