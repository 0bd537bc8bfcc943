#include "app/driver/run.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"
#include "app/driver/run_observers.hpp"
#include "app/driver/signals.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/checkpoint.hpp"
#include "app/io/dump.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/series.hpp"
#include "app/io/summary.hpp"
#include "app/io/tracked_file.hpp"
#include "app/setup/initial_state.hpp"
#include "app/util/format.hpp"
#include "physics/analysis/observables.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace trayseg {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return format_number(v); }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The --set items of the run's first part, from the summary.json it wrote
// (none if it is missing or unreadable: the resolved scenario.toml has them
// as a comment too).
std::vector<std::string> earlier_overrides(const fs::path& dir) {
  try {
    const nlohmann::json j = nlohmann::json::parse(read_text(dir / "summary.json"));
    if (j.contains("overrides")) return j["overrides"].get<std::vector<std::string>>();
  } catch (const std::exception&) {
  }
  return {};
}

// Everything a run needs, made by run_command (fresh) or resume_command.
struct Session {
  Scenario s;
  std::string scenario_source;  // the file the run started from (summary.json "scenario")
  std::string scenario_toml;    // the resolved scenario = OUT/scenario.toml
  DiscState init;               // the state the backend was created from
  std::unique_ptr<Backend> backend;
  fs::path out;
  bool progress = true;
  bool video = true;
  bool force = false;
  double init_seconds = 0;
  std::optional<Checkpoint> resumed;  // a resumed run continues from it
  std::string resumed_from;           // its file
  std::vector<std::string> overrides; // the --set items that made the scenario (summary.json)
};

// The run's outputs as they are while it runs.
struct Outputs {
  TrackedFile dump, series;
  VideoSink video;
  std::string video_file;         // video.mp4, or video_part<k>.mp4 for resumed part k
  std::vector<VideoPart> videos;  // the earlier parts' videos
  nlohmann::ordered_json base;    // the summary's fixed fields
  std::string joined;             // what became of a resumed run's video parts ("" = not joined yet)
  std::uint64_t joined_frames = 0;  // frames of the joined video.mp4 (0 = not joined)
};

nlohmann::ordered_json summary_base(const Outputs& o, const std::string& status) {
  nlohmann::ordered_json j = o.base;
  j["status"] = status;
  j["interrupted"] = status == "interrupted";
  return j;
}

// scenario.toml, the dump and the series (new, or cut back to the
// checkpoint's marks), and the summary with status "incomplete" (a run that
// dies leaves it behind). Throws std::runtime_error.
void open_outputs(const Session& ss, std::uint32_t part, Outputs& o) {
  const fs::path& out = ss.out;
  o.base["scenario"] = ss.scenario_source;
  o.base["backend"] = ss.backend->name();
  o.base["overrides"] = ss.overrides;  // the --set items that made the scenario
  o.video_file = part == 1 ? "video.mp4" : "video_part" + std::to_string(part) + ".mp4";
  if (!ss.resumed) {
    fs::create_directories(out);
    if (ss.force) remove_stale_run_files(out);
    write_text_file(out / "scenario.toml", ss.scenario_toml);
    o.dump.create(out / "dump.lammpstrj");
    o.series.create(out / "series.csv");
    o.series.write(series_header(ss.s.model()));
  } else {
    o.dump.continue_at(out / "dump.lammpstrj", ss.resumed->dump);
    o.series.continue_at(out / "series.csv", ss.resumed->series);
    o.videos = ss.resumed->videos;
  }
  nlohmann::ordered_json j = summary_base(o, "incomplete");
  j["note"] = "written when the run started and replaced when it ends; if it is still here, the run was killed "
              "or crashed: the outputs are partial, and trayseg resume continues from checkpoint.bin if there is one";
  j["part"] = part;
  write_json_atomically(out / "summary.json", j);
}

void open_video(const Session& ss, const RenderOptions& ropt, Outputs& o) {
  if (!ss.video) return;
  try {
    const Model& m = ss.backend->model();
    const std::string codec =
        o.video.open((ss.out / o.video_file).string(), ss.s.video_fps, frame_layout(m.Lx, m.Ly, ropt).size);
    if (codec != "avc1")
      std::cerr << "warning: H.264 (avc1) is not available; " << o.video_file << " is written as " << codec << "\n";
  } catch (const std::exception& e) {
    std::cerr << "warning: no video: " << e.what() << "\n";
  }
}

// A completed run that was resumed has a video per part: they are joined
// into video.mp4 (without re-encoding) when each part holds exactly the
// frames its checkpoint recorded (a part cut short by a kill holds more, or
// is unreadable: then the parts are kept and the summary says why).
void join_videos(const fs::path& out, Outputs& o) {
  if (o.videos.size() < 2) return;
  std::vector<std::string> files;
  std::uint64_t frames = 0;
  for (const VideoPart& v : o.videos) {
    const std::string f = (out / v.file).string();
    const long long have = video_frame_count(f);
    if (have != (long long)v.frames) {
      o.joined = "the parts are kept, not joined: " + v.file + " holds " +
                 (have < 0 ? std::string("no readable video") : std::to_string(have) + " frames") + " where the run wrote " +
                 std::to_string(v.frames) + " up to its checkpoint; render the whole dump with trayseg render";
      std::cerr << "warning: " << o.joined << "\n";
      return;
    }
    files.push_back(f);
    frames += v.frames;
  }
  const JoinResult r = join_video_parts(files, (out / "video.mp4").string());
  if (!r.ok) {
    o.joined = r.message + "; render the whole dump with trayseg render";
    std::cerr << "warning: " << o.joined << "\n";
    return;
  }
  o.joined = "the parts were joined into video.mp4 (" + std::to_string(frames) + " frames)";
  o.videos = {VideoPart{"video.mp4", o.videos.front().first_step, frames}};
  o.video_file = "video.mp4";
  o.joined_frames = frames;
}

// What the run loop ended with, for the summary and the closing lines.
struct Ending {
  int status = kExitOk;
  int signal = 0;
  std::string failure;               // message of a failed run
  nlohmann::ordered_json failure_j;  // the same, as fields
  double wall = 0;                   // of this part (s)
};

// The outcome of the loop as the run reports it: on a guard trip the bad
// state goes to failure_state.lammpstrj and the last good state to a
// checkpoint from which `trayseg resume` meets the failure again; on a
// signal, a checkpoint of the state now.
void conclude(const Session& ss, const Outcome& r, Simulation& sim, Checkpointer& ck, Ending& e) {
  const Model& m = sim.model();
  const std::string name = sim.backend().name();
  if (r.status == Outcome::Status::Stopped) {
    e.status = kExitFailure;
    e.failure = r.message;
    const GuardTrip& t = *r.trip;
    e.failure_j = {{"disc", t.disc}, {"dump_id", t.disc + 1}, {"step", r.step}, {"time", r.time},
                   {"backend", name}, {"what", t.what}, {"likely_cause", t.cause}};
    write_text_file(ss.out / "failure_state.lammpstrj", dump_frame_text(r.time, r.step, m.Lx, m.Ly, sim.state()));
    if (ck.write_last_good()) {
      e.failure_j["checkpoint_step"] = ck.last_good_step();
      e.failure_j["reproduce"] = "trayseg resume " + ss.out.string() + " (continues from step " +
                                 std::to_string(ck.last_good_step()) +
                                 " and meets the failure again; failure_state.lammpstrj holds the state that was "
                                 "refused)";
    }
  } else if (r.status == Outcome::Status::Error) {
    e.status = kExitFailure;
    e.failure = r.message;
    e.failure_j = {{"step", r.step}, {"time", r.time}, {"backend", name}, {"what", r.message}};
  } else if (r.status == Outcome::Status::Interrupted) {
    e.signal = r.signal;
    ck.write_now();
  }
}

void write_summary(const Session& ss, const Simulation& sim, Outputs& o, const VideoWriter& vw, const Ending& e,
                   std::uint64_t step0, std::size_t video_frames, const std::string& codec) {
  const Scenario& s = ss.s;
  const Checkpoint* from = ss.resumed ? &*ss.resumed : nullptr;
  const std::uint32_t part = from ? from->parts + 1 : 1;
  const double prior_wall = from ? from->wall_time : 0.0;
  const double prior_render = from ? from->render_wall_time : 0.0;
  const double dt = sim.model().dt, t = sim.time();
  const std::uint64_t step = sim.step();
  const std::size_t n = ss.init.size();
  const bool completed = e.status == kExitOk && e.signal == 0;
  const bool interrupted = e.signal != 0 && e.status == kExitOk;
  nlohmann::ordered_json j = summary_base(o, completed ? "completed" : interrupted ? "interrupted" : "failed");
  if (!e.failure.empty()) {
    j["failure"] = e.failure;
    j["failure_details"] = e.failure_j;
  }
  if (!completed)
    j["outputs"] = "partial: dump.lammpstrj and series.csv end at t = " + num(t) + " s of " + num(s.duration) + " s";
  if (e.signal) j["signal"] = signal_name(e.signal);
  if (interrupted) j["resume"] = "trayseg resume " + ss.out.string();
  j["steps"] = step;
  j["dt"] = dt;
  j["simulated_time"] = t;
  j["wall_time"] = prior_wall + e.wall;
  j["wall_time_this_part"] = e.wall;
  j["init_wall_time"] = from ? from->init_wall_time : ss.init_seconds;
  j["parts"] = part;
  if (from) j["resumed_from"] = {{"checkpoint", ss.resumed_from}, {"step", step0}, {"time", double(step0) * dt}};
  j["discs"] = n;
  j["count_big"] = std::count(ss.init.species.begin(), ss.init.species.end(), 0);
  j["count_small"] = std::count(ss.init.species.begin(), ss.init.species.end(), 1);
  j["area_fraction_big"] = area_fraction(ss.init, 0, s.Lx, s.Ly);
  j["area_fraction_small"] = area_fraction(ss.init, 1, s.Lx, s.Ly);
  // Speed of the physics alone, this part: rendering and encoding time taken out.
  const double physics_wall = e.wall - vw.render_seconds();
  j["particle_steps_per_second"] = physics_wall > 0 ? double(step - step0) * double(n) / physics_wall : 0.0;
  j["wall_seconds_per_simulated_second"] = t > 0 ? (prior_wall + e.wall) / t : 0.0;
  j["threads"] = sim.backend().threads();  // those used: Box2D steps on one
  if (!codec.empty())
    j["video"] = {{"file", o.video_file}, {"codec", codec}, {"frames", o.joined_frames ? o.joined_frames : video_frames},
                  {"fps", s.video_fps}, {"speedup", s.video_speedup}};
  if (o.videos.size() > 1 || part > 1) {
    nlohmann::ordered_json parts = nlohmann::ordered_json::array();
    for (const VideoPart& v : o.videos)
      parts.push_back({{"file", v.file}, {"from_time", double(v.first_step) * dt}, {"frames", v.frames}});
    j["video_parts"] = parts;
    j["video_note"] = o.joined.empty() ? "each resumed part of the run has its own video, starting at the checkpoint "
                                         "it continues from; they are joined into video.mp4 when the run completes"
                                       : o.joined;
  }
  j["render_wall_time"] = prior_render + vw.render_seconds();
  j["seed"] = s.seed;
  j["versions"] = versions_json();
  write_json_atomically(ss.out / "summary.json", j);
}

int execute(Session& ss) {
  using clock = std::chrono::steady_clock;
  const Scenario& s = ss.s;
  const Model m = ss.backend->model();  // run.dt, or box2d.dt for the Box2D backend
  const double dt = m.dt;
  const Checkpoint* from = ss.resumed ? &*ss.resumed : nullptr;
  const std::uint64_t step0 = ss.backend->step_count();
  const std::uint64_t total = steps_of(s.duration, dt);
  const std::uint32_t part = from ? from->parts + 1 : 1;
  std::vector<std::uint64_t> snapshot_steps;
  if (ss.video)
    for (double t : s.video_snapshots) snapshot_steps.push_back(steps_of(t, dt));

  SignalScope signals;
  Outputs o;
  try {
    open_outputs(ss, part, o);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
  RenderOptions ropt = render_options(s);
  ropt.overlay_text = settings_text(ss.backend->name(), m, ss.init);
  open_video(ss, ropt, o);

  SimulationOptions so;
  so.guard = guard_limits(s.init_max_overlap);
  so.stop_on_signal = true;
  so.progress = ss.progress;
  so.progress_total = s.duration;
  Simulation sim(std::move(ss.backend), so);
  const auto t0 = clock::now();
  auto wall_now = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  VideoWriter vw(o.video, m, ropt, Cadence(s.video_frame_interval(), dt), snapshot_steps, ss.out);
  SeriesWriter series(o.series, m, Cadence(s.series_interval, dt));
  DumpWriter dump(o.dump, m, Cadence(s.dump_interval, dt));
  auto make = [&](std::vector<std::uint8_t> blob, std::uint64_t at, const OutputMark& dm, const OutputMark& sm,
                  std::uint64_t frames, double wall, double render) {
    Checkpoint c;
    c.program_version = trayseg_version();
    c.scenario_source = ss.scenario_source;
    c.scenario_toml = ss.scenario_toml;
    c.backend = sim.backend().name();
    c.step = at;
    c.time = double(at) * dt;
    c.init = ss.init;
    c.backend_state = std::move(blob);
    c.dump = dm;
    c.series = sm;
    c.wall_time = (from ? from->wall_time : 0.0) + wall;
    c.render_wall_time = (from ? from->render_wall_time : 0.0) + render;
    c.init_wall_time = from ? from->init_wall_time : ss.init_seconds;
    c.parts = part;
    c.video = ss.video;
    c.videos = o.videos;
    if (o.video.is_open()) c.videos.push_back(VideoPart{o.video_file, step0, frames});
    return c;
  };
  Checkpointer ck(sim.backend(), ss.out, o.dump, o.series, o.video, vw, s.checkpoint_interval, total, wall_now, make);
  // Attached in the order a stop writes them: frame, series row, dump frame.
  for (Observer* ob : std::initializer_list<Observer*>{&vw, &series, &dump, &ck}) sim.attach(*ob);

  Ending e;
  try {
    Outcome r = from ? Outcome{} : sim.start();
    if (r.ok()) {
      ck.keep_good();
      r = sim.run_until(total);
    }
    conclude(ss, r, sim, ck, e);
  } catch (const std::exception& ex) {
    e.status = kExitFailure;
    e.failure = std::string("the run stopped on an error at step ") + std::to_string(sim.step()) + ": " + ex.what();
    e.failure_j = {{"step", sim.step()}, {"time", sim.time()}, {"backend", sim.backend().name()}, {"what", ex.what()}};
  }
  e.wall = wall_now();
  o.dump.close();
  o.series.close();
  const std::size_t video_frames = o.video.frame_count();
  const std::string codec = o.video.codec();
  o.video.close();
  if (!codec.empty()) o.videos.push_back(VideoPart{o.video_file, step0, video_frames});
  const bool completed = e.status == kExitOk && e.signal == 0;
  if (completed) {  // nothing left to resume
    for (const char* f : {kCheckpointFile, kCheckpointPrevFile}) fs::remove(ss.out / f);
    join_videos(ss.out, o);
  }
  try {
    write_summary(ss, sim, o, vw, e, step0, video_frames, codec);
  } catch (const std::exception& ex) {
    std::cerr << "error: " << ex.what() << "\n";
    e.status = kExitFailure;
  }
  if (!e.failure.empty()) {
    std::cerr << "error: " << e.failure << "\n";
    if (e.failure_j.contains("reproduce")) std::cerr << "to reproduce: " << std::string(e.failure_j["reproduce"]) << "\n";
  }
  if (e.signal != 0 && e.status == kExitOk) {
    std::cerr << "interrupted by " << signal_name(e.signal) << " at step " << sim.step() << " (t = " << num(sim.time())
              << " s); checkpoint written; continue with: trayseg resume " << ss.out.string() << "\n";
    return 128 + e.signal;
  }
  std::cerr << (e.status == kExitOk ? "wrote " : "partial outputs (status \"failed\" in summary.json): ")
            << ss.out.string() << "/{scenario.toml,dump.lammpstrj,series.csv,summary.json"
            << (codec.empty() ? "" : "," + o.video_file);
  for (const std::string& f : vw.snapshots_written()) std::cerr << "," << f;
  std::cerr << "}\n";
  return e.status;
}

// The scenario, the initial state and the backend of a fresh run: every
// refusal (exit 2) happens here, before the folder exists. Nothing is
// written yet, so a signal while the initial state is packed ends the
// command at once, with a word.
int prepare(const RunOptions& o, Session& ss) {
  const ExitOnSignal quit("interrupted while preparing the run (packing the initial state); nothing was written");
  try {
    ss.s = load_for_output(o.scenario, o.overrides, ss.out, o.force, /*out_given=*/!o.out.empty(),
                           ResourceOptions{resolve_threads(o.threads), {}, true, 0});
    // A dense start takes seconds to pack: say what is happening.
    if (ss.progress && ss.s.init_kind != "file")
      std::cerr << "packing the initial state (init.kind = " << ss.s.init_kind << ")\n";
    ss.init = build_initial_state(ss.s);
    // An initial state the guard refuses (a hostile init.file) is bad input.
    const std::string name = ss.s.backend;
    check_initial_state(ss.s, ss.init, name);
    ss.backend = make_backend(ss.s, ss.init, resolve_threads(o.threads));
    if (const auto t = check_overlap(ss.init, ss.backend->model(), name, ss.backend->take_diagnostics().max_overlap,
                                     guard_limits(ss.s.init_max_overlap)))
      refuse_initial_state(ss.s, ss.init, name, *t);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

int run_command(const RunOptions& o) {
  using clock = std::chrono::steady_clock;
  // 1. Everything that can refuse the input happens before the folder exists.
  Session ss;
  ss.out = o.out.empty() ? fs::path("runs") / fs::path(o.scenario).stem() : fs::path(o.out);
  ss.progress = o.progress;
  ss.video = o.video;
  ss.force = o.force;
  const auto t_init = clock::now();
  if (const int refused = prepare(o, ss)) return refused;
  ss.init_seconds = std::chrono::duration<double>(clock::now() - t_init).count();
  ss.scenario_source = ss.s.source;
  ss.scenario_toml = ss.s.to_toml();
  ss.overrides = ss.s.overrides;
  return execute(ss);
}

int resume_command(const ResumeOptions& o) {
  const fs::path dir(o.dir);
  auto refuse = [](const std::string& msg) {
    std::cerr << "error: " << msg << "\n";
    return kExitBadInput;
  };
  if (!fs::is_directory(dir)) return refuse(dir.string() + ": no such run folder");
  const fs::path file = o.checkpoint.empty() ? dir / kCheckpointFile : fs::path(o.checkpoint);
  const fs::path prev = dir / kCheckpointPrevFile;
  Session ss;
  Checkpoint c;
  try {
    c = read_checkpoint(file);
  } catch (const CheckpointError& e) {
    std::string msg = e.what();
    if (!fs::exists(file)) {
      const fs::path sum = dir / "summary.json";
      if (fs::is_regular_file(sum) && read_text(sum).find("\"status\": \"completed\"") != std::string::npos)
        msg += " (the run is complete: summary.json has status \"completed\"; nothing to resume)";
    }
    if (fs::absolute(file).lexically_normal() != fs::absolute(prev).lexically_normal() && fs::exists(prev)) {
      try {
        const Checkpoint p = read_checkpoint(prev);
        msg += "\nthe previous checkpoint " + prev.string() + " is intact (step " + std::to_string(p.step) +
               ", t = " + num(p.time) + " s): resume from it with\n  trayseg resume " + dir.string() +
               " --checkpoint " + prev.string();
      } catch (const CheckpointError& e2) {
        msg += "\nthe previous checkpoint is refused too: " + std::string(e2.what());
      }
    }
    return refuse(msg);
  }
  // The scenario: the checkpoint's own copy, which DIR/scenario.toml must still equal.
  const fs::path sc = dir / "scenario.toml";
  if (!fs::is_regular_file(sc) || read_text(sc) != c.scenario_toml)
    return refuse(sc.string() + ": " + (fs::is_regular_file(sc) ? "differs from" : "is missing; it was") +
                  " the scenario the checkpoint " + file.string() +
                  " was written with; restore it (the checkpoint holds a copy) or start a new run");
  try {
    std::vector<std::string> warnings;
    ss.s = parse_scenario(c.scenario_toml, sc.string(), {}, &warnings, /*check_files=*/false);
    ss.backend = make_backend(ss.s, c.init, resolve_threads(o.threads));
  } catch (const ScenarioError& e) {
    return refuse(file.string() + ": " + e.what());
  }
  if (ss.backend->name() != c.backend)
    return refuse(file.string() + ": holds a state of the " + c.backend + " backend, the scenario selects " +
                  ss.backend->name());
  try {
    ss.backend->restore(c.backend_state);
  } catch (const std::exception& e) {
    return refuse(file.string() + ": the backend refuses its state: " + e.what());
  }
  {
    // Runs only write checkpoints of states that passed the guard.
    DiscState st;
    ss.backend->read_state(st);
    if (const auto trip = check_state(st, ss.backend->model(), ss.backend->name(), guard_limits(ss.s.init_max_overlap)))
      return refuse(file.string() + ": its state fails the guard: " +
                    describe(*trip, st, ss.backend->step_count(), ss.backend->time(), ss.backend->name()));
  }
  // The outputs must still begin with what the run had written at the checkpoint.
  for (const auto& [name, mark] : {std::pair{"dump.lammpstrj", c.dump}, std::pair{"series.csv", c.series}}) {
    const fs::path p = dir / name;
    if (!fs::is_regular_file(p)) return refuse(p.string() + ": missing; the checkpoint continues it");
    OutputMark now;
    try {
      now = mark_of_prefix(p, mark.bytes);
    } catch (const std::exception& e) {
      return refuse(std::string(e.what()) + ": it was changed after the checkpoint " + file.string() +
                    "; cannot continue it");
    }
    if (now.crc != mark.crc)
      return refuse(p.string() + ": its first " + std::to_string(mark.bytes) +
                    " bytes differ from what the run had written at the checkpoint " + file.string() +
                    "; cannot continue it");
  }
  // A refused checkpoint.bin is moved aside, so that the next checkpoint
  // does not keep it as the previous one.
  const fs::path cur = dir / kCheckpointFile;
  if (fs::absolute(file).lexically_normal() != fs::absolute(cur).lexically_normal() && fs::exists(cur)) {
    try {
      (void)read_checkpoint(cur);
    } catch (const CheckpointError&) {
      fs::rename(cur, dir / "checkpoint.refused.bin");
      std::cerr << "note: moved the refused " << cur.string() << " to checkpoint.refused.bin\n";
    }
  }
  std::cerr << "resuming " << dir.string() << " from " << file.string() << ": step " << c.step << ", t = "
            << num(c.time) << " s\n";
  ss.scenario_source = c.scenario_source;
  ss.scenario_toml = c.scenario_toml;
  ss.overrides = earlier_overrides(dir);
  ss.init = c.init;
  ss.out = dir;
  ss.progress = o.progress;
  ss.video = c.video && o.video;
  ss.resumed_from = file.string();
  ss.resumed = std::move(c);
  return execute(ss);
}

}  // namespace trayseg
