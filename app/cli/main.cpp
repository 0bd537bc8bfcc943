// trayseg: granular mixtures on a horizontally oscillating tray.
#include "app/studies/accuracy.hpp"
#include "app/studies/analyze.hpp"
#include "app/studies/bench.hpp"
#include "app/studies/compare.hpp"
#include "app/studies/depletion.hpp"
#include "app/studies/stability.hpp"
#include "app/studies/sweep.hpp"
#include "app/studies/export_lammps.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/run_folder.hpp"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace {

// Option checks whose messages say what is allowed (CLI11's own print the
// whole range of a double).
CLI::Validator positive_real() {
  return CLI::Validator(
      [](std::string& in) -> std::string {
        char* e = nullptr;
        const double v = std::strtod(in.c_str(), &e);
        if (in.empty() || *e != '\0' || !std::isfinite(v)) return "'" + in + "' is not a number";
        return v > 0 ? std::string() : "'" + in + "' must be > 0";
      },
      "> 0");
}
CLI::Validator int_range(long lo, long hi) {
  const std::string allowed = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, allowed](std::string& in) -> std::string {
        char* e = nullptr;
        errno = 0;
        const long v = std::strtol(in.c_str(), &e, 10);
        if (in.empty() || *e != '\0' || errno != 0 || v < lo || v > hi) return "'" + in + "': " + allowed;
        return std::string();
      },
      std::to_string(lo) + ".." + std::to_string(hi));
}
CLI::Validator positive_int() { return int_range(1, 1000000000).description(">= 1"); }

// --no-X sets `on` to false (CLI11's "!--no-X" shows a default of {false}
// in the help, which reads as the opposite).
void off_flag(CLI::App* c, const std::string& name, bool& on, const std::string& what) {
  c->add_flag_callback(name, [&on] { on = false; }, what);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trayseg: discs on a horizontally oscillating tray (cgs units)"};
  app.require_subcommand(1);

  trayseg::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario: dumps, series.csv, summary.json");
  run_cmd->add_option("scenario", run.scenario, "scenario file (TOML)")->required();
  run_cmd->add_option("--out", run.out, "output folder (default runs/<scenario name>)");
  run_cmd->add_option("--set", run.overrides, "override a scenario key: key=value (repeatable)");
  run_cmd->add_option("--threads", run.threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(int_range(0, 1024));
  run_cmd->add_flag("--force", run.force, "write into a non-empty output folder");
  off_flag(run_cmd, "--no-progress", run.progress, "no progress line on stderr");
  off_flag(run_cmd, "--no-video", run.video, "no video.mp4 and no PNG snapshots");

  std::string render_dir;
  trayseg::RunRenderOptions render;
  double render_fps = 0;
  auto* render_cmd = app.add_subcommand(
      "render", "render a run folder's dump to render.mp4 (one frame per dump frame) and last_frame.png");
  render_cmd->add_option("dir", render_dir, "run folder")->required()->check(CLI::ExistingDirectory);
  render_cmd->add_option("--fps", render_fps, "frames per second (default: the scenario's video.fps)")
      ->check(positive_real());
  render_cmd->add_option("--stride", render.stride, "use every n-th dump frame")->check(positive_int());
  render.video = "render.mp4";  // never replaces the video.mp4 written live by run
  render_cmd->add_option("--video", render.video, "file name of the video inside the folder (default render.mp4; "
                                                "never the run's own video.mp4 or video_part<k>.mp4)");

  // resume: continue a run from its checkpoint (app/driver/run.hpp, app/io/checkpoint.hpp).
  trayseg::ResumeOptions resume;
  auto* resume_cmd = app.add_subcommand(
      "resume", "continue an interrupted run from DIR/checkpoint.bin: dump.lammpstrj and series.csv are "
                "continued, the video goes to video_part<k>.mp4");
  resume_cmd->add_option("dir", resume.dir, "run folder")->required();
  resume_cmd->add_option("--checkpoint", resume.checkpoint,
                         "checkpoint file (default DIR/checkpoint.bin; DIR/checkpoint.prev.bin is the one before)");
  resume_cmd->add_option("--threads", resume.threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(int_range(0, 1024));
  off_flag(resume_cmd, "--no-progress", resume.progress, "no progress line on stderr");
  off_flag(resume_cmd, "--no-video", resume.video, "no video for the resumed part");

  trayseg::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "particle-steps per second on 1 and 2 threads");
  bench_cmd->add_option("scenario", bench.scenario, "scenario file (default scenarios/stripes.toml)");
  bench_cmd->add_option("--set", bench.overrides, "override a scenario key: key=value");
  bench_cmd->add_option("--threads", bench.threads, "thread counts to compare")->check(positive_int())->capture_default_str();
  bench_cmd->add_option("--seconds", bench.seconds, "wall time per measurement (s)")->check(positive_real())->capture_default_str();
  bench_cmd->add_option("--rounds", bench.rounds, "alternating rounds, best kept")->check(positive_int())->capture_default_str();
  off_flag(bench_cmd, "--no-per-core", bench.per_core, "skip the single-thread runs pinned to each core");

  trayseg::CompareOptions compare;
  auto* compare_cmd = app.add_subcommand(
      "compare", "run the reference and Box2D from one initial state, same seed and time step: "
                 "compare.csv, compare.json, compare.mp4, compare_overlay.mp4, compare.png. The common step "
                 "is Box2D's (box2d.dt, or automatic from the density), at most half the reference's "
                 "stability limit; run.dt is not used; choose a smaller one with --set box2d.dt=...");
  compare_cmd->add_option("scenario", compare.scenario, "scenario file (TOML)")->required();
  compare_cmd->add_option("--out", compare.out, "output folder (default runs/compare_<scenario name>)");
  compare_cmd->add_option("--set", compare.overrides, "override a scenario key for both backends: key=value (repeatable)");
  compare_cmd->add_option("--threshold", compare.threshold,
                          "decorrelation: mean position difference in units of D_b (default 0.5)")
      ->check(positive_real());
  compare_cmd->add_option("--overlay-speedup", compare.overlay_speedup,
                          "simulated seconds per second of compare_overlay.mp4 (default 0.25)")
      ->check(positive_real());
  compare_cmd->add_flag("--force", compare.force, "write into a non-empty output folder");
  off_flag(compare_cmd, "--no-progress", compare.progress, "no progress line on stderr");
  off_flag(compare_cmd, "--no-video", compare.video, "no compare.mp4 and compare_overlay.mp4");

  // export-lammps: the scenario as a LAMMPS deck (app/studies/export_lammps.hpp, docs/lammps.md).
  trayseg::ExportLammpsOptions lammps;
  auto* lammps_cmd = app.add_subcommand(
      "export-lammps", "write the scenario as a LAMMPS run: in.trayseg, data.trayseg, run.sh "
                       "(its dump.lammpstrj and series.csv read back with trayseg render)");
  lammps_cmd->add_option("scenario", lammps.scenario, "scenario file (TOML)")->required();
  lammps_cmd->add_option("--out", lammps.out, "output folder (default runs/lammps_<scenario name>)");
  lammps_cmd->add_option("--set", lammps.overrides, "override a scenario key: key=value (repeatable)");
  lammps_cmd->add_flag("--force", lammps.force, "write into a non-empty output folder");

  trayseg::DepletionOptions depletion;
  auto* depletion_cmd = app.add_subcommand(
      "depletion", "Fig. 2: two fixed big discs at surface gap r in small discs; mean force F(r) and "
                   "potential V(r)/kT: depletion.csv, depletion.json, depletion.png");
  depletion_cmd->add_option("scenario", depletion.scenario, "scenario file (TOML), e.g. scenarios/depletion.toml")
      ->required();
  depletion_cmd->add_option("--out", depletion.out, "output folder (default runs/depletion_<scenario name>)");
  depletion_cmd->add_option("--set", depletion.overrides, "override a scenario key: key=value (repeatable)");
  depletion_cmd->add_option("--gaps", depletion.gaps, "surface gaps (cm): first:step:last or a comma list")
      ->capture_default_str();
  depletion_cmd->add_option("--equilibrate", depletion.equilibrate, "time before averaging, per gap (s)")
      ->capture_default_str();
  depletion_cmd->add_option("--blocks", depletion.blocks, "blocks of the average (error bars)")->capture_default_str();
  depletion_cmd->add_option("--threads", depletion.threads, "gaps run at once (0 = all cores)")
      ->check(int_range(0, 1024));
  depletion_cmd->add_flag("--force", depletion.force, "write into a non-empty output folder");
  off_flag(depletion_cmd, "--no-progress", depletion.progress, "no progress lines on stderr");

  trayseg::SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand(
      "sweep", "a grid of scenario overrides, one run per point, classified M/LS/CS/G: "
               "phase_diagram.csv, phase_diagram.png (resumable)");
  sweep_cmd->add_option("scenario", sweep.scenario, "scenario file (TOML)")->required();
  sweep_cmd->add_option("--grid", sweep.grid, "an axis: key=v1,v2,... (repeatable; the first is horizontal)")
      ->required();
  sweep_cmd->add_option("--out", sweep.out, "output folder (default runs/sweep_<scenario name>); "
                                            "the same command on the same folder resumes");
  sweep_cmd->add_option("--set", sweep.overrides, "override a scenario key for every point: key=value");
  sweep_cmd->add_option("--jobs", sweep.jobs, "runs at once, one thread each (0 = all cores)")
      ->check(int_range(0, 1024));
  sweep_cmd->add_flag("--video", sweep.video, "a video.mp4 per point (default: none)");
  sweep_cmd->add_option("--window", sweep.window, "classification window at the end of each run (s)")
      ->check(positive_real())->capture_default_str();
  off_flag(sweep_cmd, "--no-progress", sweep.progress, "no progress lines on stderr");

  // analyze: the analysis measures of a run folder or dump (app/studies/analyze.hpp).
  trayseg::AnalyzeOptions analyze;
  auto* analyze_cmd = trayseg::add_analyze_command(app, analyze);

  // accuracy: speed against error of the backends' settings (app/studies/accuracy.hpp, docs/accuracy.md).
  trayseg::accuracy::AccuracyOptions accuracy;
  auto* accuracy_cmd = app.add_subcommand(
      "accuracy", "cost and error of each backend setting against a converged reference: "
                  "speed_vs_error.csv, speed_vs_error.png, speed_vs_error.md. Measured wall times of its runs "
                  "(--no-statistical alone, the defaults, the segregation stage): docs/accuracy.md");
  accuracy_cmd->add_option("--scenario", accuracy.scenario, "scene of the cost and statistical parts")->capture_default_str();
  accuracy_cmd->add_option("--out", accuracy.out, "output folder (default runs/accuracy)");
  accuracy_cmd->add_option("--set", accuracy.overrides, "override a scenario key: key=value (repeatable)");
  accuracy_cmd->add_option("--reference-dt", accuracy.reference_dt, "reference time steps (s); the smallest is the converged reference")
      ->capture_default_str();
  accuracy_cmd->add_option("--box2d-dt", accuracy.box2d_dt, "Box2D time steps (s)")->capture_default_str();
  accuracy_cmd->add_option("--box2d-iterations", accuracy.box2d_iterations, "Box2D velocity iterations")->capture_default_str();
  accuracy_cmd->add_option("--box2d-substeps", accuracy.box2d_substeps, "Box2D sub-steps per dt")->capture_default_str();
  accuracy_cmd->add_option("--lammps-dt", accuracy.lammps_dt, "LAMMPS peer time steps (s), run as exported decks by lmp")
      ->capture_default_str();
  off_flag(accuracy_cmd, "--no-lammps", accuracy.lammps, "no LAMMPS rows");
  accuracy_cmd->add_option("--cost-seconds", accuracy.cost_seconds, "wall time per cost measurement (s)")->capture_default_str();
  accuracy_cmd->add_option("--seeds", accuracy.stat.seeds, "ensemble size of the statistical part")->capture_default_str();
  accuracy_cmd->add_option("--duration", accuracy.stat.duration, "simulated time per ensemble run (s)")->capture_default_str();
  accuracy_cmd->add_option("--equilibrate", accuracy.stat.equilibrate, "start of the averaging window (s)")->capture_default_str();
  accuracy_cmd->add_option("--sample-interval", accuracy.stat.sample_interval, "time between samples (s)")->capture_default_str();
  off_flag(accuracy_cmd, "--no-statistical", accuracy.statistical, "skip the ensemble part");
  accuracy_cmd->add_option("--segregation", accuracy.segregation.settings,
                           "settings whose order parameter and stripe count after --segregation-time are measured, "
                           "e.g. reference:6e-6 box2d:1e-3:8:1 (each one of the swept settings; the first is the "
                           "baseline); default none: the stage is off");
  accuracy_cmd->add_option("--segregation-seeds", accuracy.segregation.seeds, "ensemble size of the segregation stage")
      ->capture_default_str();
  accuracy_cmd->add_option("--segregation-first-seed", accuracy.segregation.first_seed,
                           "first seed of the segregation stage")->capture_default_str();
  accuracy_cmd->add_option("--segregation-time", accuracy.segregation.duration,
                           "simulated time of each segregation run (s)")->capture_default_str();
  accuracy_cmd->add_option("--jobs", accuracy.jobs, "measurements at once, one thread each")->capture_default_str();
  accuracy_cmd->add_flag("--force", accuracy.force, "write into a non-empty output folder");
  off_flag(accuracy_cmd, "--no-progress", accuracy.progress, "no progress lines on stderr");

  // stability: the hard cases of both backends as a report (app/studies/stability.hpp, docs/stability.md).
  trayseg::stability::Options stability;
  auto* stability_cmd = app.add_subcommand(
      "stability", "hard cases (dense, glassy, 200 cm/s impacts, squeezes, seam corners, dt at the limits, "
                   "overlapping input, a mid-run change) on both backends: stability.md and .csv "
                   "(24 rows in about 3 min on 2 cores)");
  stability_cmd->add_option("--out", stability.out, "output folder (default runs/stability)");
  stability_cmd->add_option("--only", stability.only, "only the cases whose name contains one of these comma-separated parts "
                                            "(a part in no name is refused, with the list of names)");
  stability_cmd->add_option("--jobs", stability.jobs, "cases at once, one thread each")->capture_default_str();
  stability_cmd->add_flag("--quick", stability.quick, "every case 5x shorter (the packing of the dense starts is not)");
  stability_cmd->add_flag("--force", stability.force, "write into a non-empty output folder");
  off_flag(stability_cmd, "--no-progress", stability.progress, "no progress lines on stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints usage errors; bad command lines are bad input (exit 2).
    const int code = app.exit(e);
    return code == 0 ? 0 : trayseg::kExitBadInput;
  }
  if (*run_cmd) return trayseg::run_command(run);
  if (*accuracy_cmd) return trayseg::accuracy::accuracy_command(accuracy);
  if (*stability_cmd) return trayseg::stability::stability_command(stability);
  if (*analyze_cmd) return trayseg::analyze_command(analyze);
  if (*sweep_cmd) return trayseg::sweep_command(sweep, std::filesystem::read_symlink("/proc/self/exe").string());
  if (*depletion_cmd) return trayseg::depletion_command(depletion);
  if (*resume_cmd) return trayseg::resume_command(resume);
  if (*bench_cmd) return trayseg::bench_command(bench);
  if (*compare_cmd) return trayseg::compare_command(compare);
  if (*lammps_cmd) return trayseg::export_lammps_command(lammps);
  if (*render_cmd) {
    try {
      // The [video] keys of the run's resolved scenario; its init.file may have moved.
      trayseg::check_render_video_name(render.video);
      const trayseg::Scenario s =
          trayseg::load_scenario(trayseg::run_folder_scenario(render_dir), {}, nullptr, /*check_files=*/false);
      render.frame = trayseg::render_options(s);
      render.fps = render_fps > 0 ? render_fps : s.video_fps;
      const auto r = trayseg::render_run_folder(render_dir, render);
      std::cerr << "wrote " << r.video_path << ": " << r.frames << " frames, " << r.codec << ", "
                << r.size.width << "x" << r.size.height << ", " << r.ms_per_frame << " ms per frame; "
                << r.snapshot_path << ": the last frame\n";
      return 0;
    } catch (const trayseg::RenderInputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return trayseg::kExitBadInput;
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
