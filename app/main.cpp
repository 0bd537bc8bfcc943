// trayseg: granular mixtures on a horizontally oscillating tray.
#include "bench.hpp"
#include "compare.hpp"
#include "run.hpp"
#include "run_folder.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"trayseg: discs on a horizontally oscillating tray (cgs units)"};
  app.require_subcommand(1);

  trayseg::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario: dumps, series.csv, summary.json");
  run_cmd->add_option("scenario", run.scenario, "scenario file (TOML)")->required();
  run_cmd->add_option("--out", run.out, "output folder (default runs/<scenario name>)");
  run_cmd->add_option("--set", run.overrides, "override a scenario key: key=value (repeatable)");
  run_cmd->add_option("--threads", run.threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_flag("--force", run.force, "write into a non-empty output folder");
  run_cmd->add_flag("!--no-progress", run.progress, "no progress line on stderr");
  run_cmd->add_flag("!--no-video", run.video, "no video.mp4 and no PNG snapshots");

  std::string render_dir;
  trayseg::RunRenderOptions render;
  double render_fps = 0;
  auto* render_cmd = app.add_subcommand("render", "render a run folder's dump to video.mp4 (one frame per dump frame)");
  render_cmd->add_option("dir", render_dir, "run folder")->required()->check(CLI::ExistingDirectory);
  render_cmd->add_option("--fps", render_fps, "frames per second (default: the scenario's video.fps)")
      ->check(CLI::PositiveNumber);
  render_cmd->add_option("--stride", render.stride, "use every n-th dump frame")->check(CLI::PositiveNumber);
  render.video = "render.mp4";  // never replaces the video.mp4 written live by run
  render_cmd->add_option("--video", render.video, "file name of the video inside the folder (default render.mp4)");

  trayseg::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "particle-steps per second on 1 and 2 threads");
  bench_cmd->add_option("scenario", bench.scenario, "scenario file (default scenarios/stripes.toml)");
  bench_cmd->add_option("--set", bench.overrides, "override a scenario key: key=value");
  bench_cmd->add_option("--threads", bench.threads, "thread counts to compare")->check(CLI::PositiveNumber);
  bench_cmd->add_option("--seconds", bench.seconds, "wall time per measurement (s)")->check(CLI::PositiveNumber);
  bench_cmd->add_option("--rounds", bench.rounds, "alternating rounds, best kept")->check(CLI::PositiveNumber);

  trayseg::CompareOptions compare;
  auto* compare_cmd = app.add_subcommand(
      "compare", "run the reference and Box2D from one initial state, same seed and time step: "
                 "compare.csv, compare.json, compare.mp4, compare_overlay.mp4, compare.png");
  compare_cmd->add_option("scenario", compare.scenario, "scenario file (TOML)")->required();
  compare_cmd->add_option("--out", compare.out, "output folder (default runs/compare_<scenario name>)");
  compare_cmd->add_option("--set", compare.overrides, "override a scenario key for both backends: key=value (repeatable)");
  compare_cmd->add_option("--threshold", compare.threshold,
                          "decorrelation: mean position difference in units of D_b (default 0.5)")
      ->check(CLI::PositiveNumber);
  compare_cmd->add_option("--overlay-speedup", compare.overlay_speedup,
                          "simulated seconds per second of compare_overlay.mp4 (default 0.25)")
      ->check(CLI::PositiveNumber);
  compare_cmd->add_flag("--force", compare.force, "write into a non-empty output folder");
  compare_cmd->add_flag("!--no-progress", compare.progress, "no progress line on stderr");
  compare_cmd->add_flag("!--no-video", compare.video, "no compare.mp4 and compare_overlay.mp4");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints usage errors; bad command lines are bad input (exit 2).
    const int code = app.exit(e);
    return code == 0 ? 0 : trayseg::kExitBadInput;
  }
  if (*run_cmd) return trayseg::run_command(run);
  if (*bench_cmd) return trayseg::bench_command(bench);
  if (*compare_cmd) return trayseg::compare_command(compare);
  if (*render_cmd) {
    try {
      // The [video] keys of the run's resolved scenario; its init.file may have moved.
      const trayseg::Scenario s =
          trayseg::load_scenario(render_dir + "/scenario.toml", {}, nullptr, /*check_files=*/false);
      render.frame = trayseg::render_options(s);
      render.fps = render_fps > 0 ? render_fps : s.video_fps;
      const auto r = trayseg::render_run_folder(render_dir, render);
      std::cerr << "wrote " << r.video_path << ": " << r.frames << " frames, " << r.codec << ", "
                << r.size.width << "x" << r.size.height << ", " << r.ms_per_frame << " ms per frame\n";
      return 0;
    } catch (const trayseg::ScenarioError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return trayseg::kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return trayseg::kExitFailure;
    }
  }
  return trayseg::kExitBadInput;
}
