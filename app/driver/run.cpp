#include "app/driver/run.hpp"

#include "physics/analysis/analysis.hpp"
#include "physics/box2d/box2d_backend.hpp"
#include "app/io/checkpoint.hpp"
#include "app/io/dump.hpp"
#include "app/util/format.hpp"
#include "app/driver/guard.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/analysis/observables.hpp"
#include "app/driver/progress.hpp"
#include "render/video.hpp"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <box2d/b2_common.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>
#include <toml++/toml.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <csignal>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace trayseg {

namespace fs = std::filesystem;

std::unique_ptr<Backend> make_backend(const Scenario& s, const DiscState& init, int threads) {
  BackendOptions opt;
  opt.threads = threads;
  opt.skin = s.skin;
  if (s.backend == "reference") return make_reference_backend(s.model(), init, opt);
  if (s.backend == "box2d") {
    Box2DOptions b;
    b.velocity_iterations = int(s.box2d_velocity_iterations);
    b.position_iterations = int(s.box2d_position_iterations);
    b.substeps = int(s.box2d_substeps);
    b.warm_starting = s.box2d_warm_starting;
    b.continuous = s.box2d_continuous;
    b.double_positions = s.box2d_double_positions;
    b.wrap_hysteresis = s.box2d_wrap_hysteresis;
    b.ghost_margin = s.box2d_ghost_margin;
    b.wall_thickness = s.box2d_wall_thickness;
    try {
      return make_box2d_backend(s.model(), init, b);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(s.where() + ": [box2d]: " + e.what());
    }
  }
  throw ScenarioError(s.where() + ": key 'run.backend' = \"" + s.backend + "\": no such backend");
}

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? int(hw) : 1;
}

std::vector<std::pair<std::string, std::string>> library_versions() {
  auto v3 = [](long a, long b, long c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  return {
      {"box2d", v3(b2_version.major, b2_version.minor, b2_version.revision) +
                    " (b2_version; the Debian 2.4.1 library reports 2.4.0)"},
      {"opencv", CV_VERSION},
      {"eigen", v3(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"tomlplusplus", v3(TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
      {"cli11", CLI11_VERSION},
      {"nlohmann_json", v3(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                           NLOHMANN_JSON_VERSION_PATCH)},
      {"random123", "Philox4x32-10 (librandom123-dev)"},
      {"compiler", __VERSION__},
  };
}

RenderOptions render_options(const Scenario& s) {
  RenderOptions r;
  r.pixels_per_cm = s.video_pixels_per_cm;
  r.color = s.video_color == "speed" ? ColorMode::Speed : ColorMode::Species;
  r.view = s.video_view == "window" ? ViewMode::Window
           : s.video_view == "fold" ? ViewMode::Fold
                                    : ViewMode::Full;
  r.window_x0 = s.video_window_x0;
  r.window_width = s.video_window_width;
  return r;
}

namespace {

std::string snapshot_name(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "snapshot_%gs.png", t);
  return buf;
}

std::string num(double v) { return format_number(v); }

// ---- Signals: the first SIGINT/SIGTERM asks the loop to stop after the
// current chunk (at most ~0.2 s of wall time); a second one exits at once.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal != 0) {
    static const char msg[] = "\ntrayseg: second signal: exiting at once, without a checkpoint\n";
    [[maybe_unused]] const ssize_t k = ::write(2, msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  g_stop_signal = sig;
  static const char msg[] =
      "\ntrayseg: signal received: finishing the current step, writing a checkpoint (a second signal exits at once)\n";
  [[maybe_unused]] const ssize_t k = ::write(2, msg, sizeof msg - 1);
}

// Installs the handlers for the lifetime of a run; restores the previous ones.
class SignalScope {
 public:
  SignalScope() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    g_stop_signal = 0;
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

// ---- An output file whose written prefix is known (length and CRC-32), so
// that a checkpoint can record it and a resumed run can cut the file back.
class TrackedFile {
 public:
  void create(const fs::path& p) {
    path_ = p;
    out_.open(p, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error(p.string() + ": cannot create");
    mark_ = {};
  }
  // Cuts the file back to `m` (checked by the caller) and appends after it.
  void continue_at(const fs::path& p, const OutputMark& m) {
    path_ = p;
    fs::resize_file(p, m.bytes);
    out_.open(p, std::ios::binary | std::ios::app);
    if (!out_) throw std::runtime_error(p.string() + ": cannot open for appending");
    mark_ = m;
  }
  void write(const std::string& s) {
    out_.write(s.data(), std::streamsize(s.size()));
    if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
    mark_.crc = crc32(s.data(), s.size(), mark_.crc);
    mark_.bytes += s.size();
  }
  // Everything written so far is on the disk.
  void sync() {
    out_.flush();
    if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
    sync_file(path_);
  }
  void close() {
    if (out_.is_open()) out_.close();
  }
  const OutputMark& mark() const { return mark_; }

 private:
  fs::path path_;
  std::ofstream out_;
  OutputMark mark_;
};

// The base columns, then the cheap structure measures of analysis.hpp
// (live_measures: order, m_star, stripe_wavelength, Sx_peak, Sy_peak,
// stripe_orientation, psi6_global, psi6_local).
std::string series_header(const Model& m) {
  std::string h = "t,ke_big,ke_small,kT_big,kT_small,max_overlap_over_D,wall_pressure";
  for (const auto& c : live_measures(DiscState{}, m)) h += "," + c.first;
  return h + "\n";
}

// wall_pressure: mean normal force per unit wall length over the last interval (dyn/cm).
std::string series_row(double t, const std::array<SpeciesKinetics, kSpeciesCount>& k, const Diagnostics& d,
                       double Lx, bool have_interval, const DiscState& state, const Model& m) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,", t, k[0].kinetic_energy, k[1].kinetic_energy,
                k[0].kT, k[1].kT, d.max_overlap);
  std::string row = buf;
  if (have_interval) {
    std::snprintf(buf, sizeof buf, "%.9g", (d.wall_force_bottom + d.wall_force_top) / (2 * Lx));
    row += buf;
  }
  for (const auto& c : live_measures(state, m)) {
    std::snprintf(buf, sizeof buf, ",%.6g", c.second);
    row += buf;
  }
  return row + "\n";
}

std::string dump_frame_text(double t, std::uint64_t step, const Model& m, const DiscState& s) {
  std::ostringstream os;
  write_dump_frame(os, t, step, m.Lx, m.Ly, s);
  return os.str();
}

void write_json_atomically(const fs::path& file, const nlohmann::ordered_json& j) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error(tmp.string() + ": write failed");
  }
  fs::rename(tmp, file);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Files an earlier run in the folder may have left that this run does not
// necessarily write again: its videos and snapshots (this run may have
// --no-video or other snapshot times), checkpoints, a failure state, and
// what `trayseg render` and `trayseg analyze` wrote from its dump. A --force
// run removes them, so that they cannot be mistaken for its own. (The main
// outputs are rewritten anyway.)
void remove_stale_run_files(const fs::path& out) {
  for (const char* f : {kCheckpointFile, kCheckpointPrevFile, "checkpoint.bin.tmp", "checkpoint.prev.bin.tmp",
                        "checkpoint.refused.bin", "failure_state.lammpstrj", "summary.json.tmp", "video.mp4",
                        "render.mp4", "last_frame.png", "analysis.csv", "analysis.json", "g_r.csv",
                        "interface_spectrum.csv"})
    fs::remove(out / f);
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    if ((name.rfind("video_part", 0) == 0 && ext == ".mp4") || (name.rfind("snapshot_", 0) == 0 && ext == ".png"))
      stale.push_back(e.path());
  }
  for (const fs::path& f : stale) fs::remove(f);  // not while iterating the folder
}

// Everything a run needs, made by run_command (fresh) or resume_command.
struct Session {
  Scenario s;
  std::string scenario_source;  // the file the run started from (summary.json "scenario")
  std::string scenario_toml;    // the resolved scenario = OUT/scenario.toml
  DiscState init;               // the state the backend was created from
  std::unique_ptr<Backend> backend;
  fs::path out;
  int threads = 1;
  bool progress = true;
  bool video = true;
  bool force = false;
  double init_seconds = 0;
  std::optional<Checkpoint> resumed;  // a resumed run continues from it
  std::string resumed_from;           // its file
};

int execute(Session& ss) {
  using clock = std::chrono::steady_clock;
  const Scenario& s = ss.s;
  Backend& backend = *ss.backend;
  const fs::path& out = ss.out;
  const Model& m = backend.model();
  const double dt = m.dt;  // run.dt, or box2d.dt for the Box2D backend (s)
  const std::uint64_t total = std::uint64_t(std::llround(s.duration / dt));
  const std::uint64_t dump_every = std::max<std::uint64_t>(1, std::llround(s.dump_interval / dt));
  const std::uint64_t series_every = std::max<std::uint64_t>(1, std::llround(s.series_interval / dt));
  const std::uint64_t frame_every = std::max<std::uint64_t>(1, std::llround(s.video_frame_interval() / dt));
  const std::size_t n = ss.init.size();
  const Checkpoint* from = ss.resumed ? &*ss.resumed : nullptr;
  const std::uint64_t step0 = backend.step_count();
  const std::uint32_t part = from ? from->parts + 1 : 1;
  const double prior_wall = from ? from->wall_time : 0.0;
  const double prior_render = from ? from->render_wall_time : 0.0;
  const GuardLimits limits = guard_limits(s.init_max_overlap);
  std::vector<std::uint64_t> snapshot_steps;
  for (double t : s.video_snapshots) snapshot_steps.push_back(std::uint64_t(std::llround(t / dt)));
  std::sort(snapshot_steps.begin(), snapshot_steps.end());

  SignalScope signals;
  TrackedFile dump, series;
  std::vector<VideoPart> videos = from ? from->videos : std::vector<VideoPart>{};
  const std::string video_file = part == 1 ? "video.mp4" : "video_part" + std::to_string(part) + ".mp4";

  // The summary, written at the start (status "incomplete": a run that dies
  // leaves this behind) and replaced at the end.
  nlohmann::ordered_json base;
  base["scenario"] = ss.scenario_source;
  base["backend"] = backend.name();
  auto summary_base = [&](const std::string& status) {
    nlohmann::ordered_json j = base;
    j["status"] = status;
    j["interrupted"] = status == "interrupted";
    return j;
  };

  // 2. Outputs.
  try {
    if (!from) {
      fs::create_directories(out);
      if (ss.force) remove_stale_run_files(out);
      std::ofstream f(out / "scenario.toml", std::ios::binary | std::ios::trunc);
      f << ss.scenario_toml;
      if (!f) throw std::runtime_error((out / "scenario.toml").string() + ": write failed");
      dump.create(out / "dump.lammpstrj");
      series.create(out / "series.csv");
      series.write(series_header(s.model()));
    } else {
      dump.continue_at(out / "dump.lammpstrj", from->dump);
      series.continue_at(out / "series.csv", from->series);
    }
    nlohmann::ordered_json j = summary_base("incomplete");
    j["note"] = "written when the run started and replaced when it ends; if it is still here, the run was killed "
                "or crashed: the outputs are partial, and trayseg resume continues from checkpoint.bin if there is one";
    j["part"] = part;
    write_json_atomically(out / "summary.json", j);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }

  DiscState state;
  backend.read_state(state);
  RenderOptions ropt = render_options(s);
  ropt.overlay_text = settings_text(backend.name(), m, ss.init);
  VideoSink video;
  double render_seconds = 0;
  std::vector<std::string> snapshots_written;  // for the closing "wrote" line
  auto render_now = [&](bool to_video, bool snapshot) {
    const auto r0 = clock::now();
    const cv::Mat frame = render_frame(state, m, backend.time(), ropt);
    if (to_video) video.add(frame);
    if (snapshot) {
      snapshots_written.push_back(snapshot_name(double(backend.step_count()) * dt));
      write_png((out / snapshots_written.back()).string(), frame);
    }
    render_seconds += std::chrono::duration<double>(clock::now() - r0).count();
  };
  if (ss.video) {
    try {
      const std::string codec =
          video.open((out / video_file).string(), s.video_fps, frame_layout(m.Lx, m.Ly, ropt).size);
      if (codec != "avc1")
        std::cerr << "warning: H.264 (avc1) is not available; " << video_file << " is written as " << codec << "\n";
    } catch (const std::exception& e) {
      std::cerr << "warning: no video: " << e.what() << "\n";
    }
  }
  auto snapshot_due = [&](std::uint64_t st) {
    return ss.video && std::binary_search(snapshot_steps.begin(), snapshot_steps.end(), st);
  };

  const auto t0 = clock::now();
  auto wall_now = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  std::uint64_t step = step0;
  auto make_checkpoint = [&](std::vector<std::uint8_t> blob, std::uint64_t at, const OutputMark& dm,
                             const OutputMark& sm, std::uint64_t frames, double wall, double render) {
    Checkpoint c;
    c.program_version = trayseg_version();
    c.scenario_source = ss.scenario_source;
    c.scenario_toml = ss.scenario_toml;
    c.backend = backend.name();
    c.step = at;
    c.time = double(at) * dt;
    c.init = ss.init;
    c.backend_state = std::move(blob);
    c.dump = dm;
    c.series = sm;
    c.wall_time = prior_wall + wall;
    c.render_wall_time = prior_render + render;
    c.init_wall_time = from ? from->init_wall_time : ss.init_seconds;
    c.parts = part;
    c.video = ss.video;
    c.videos = videos;
    if (video.is_open()) c.videos.push_back(VideoPart{video_file, step0, frames});
    return c;
  };
  // The last state that passed the guard, kept in memory so that a failure
  // writes a checkpoint just before it (refreshed at most every kLastGoodEvery).
  constexpr double kLastGoodEvery = 0.2;  // wall time between refreshes (s)
  struct LastGood {
    std::vector<std::uint8_t> blob;
    std::uint64_t step = 0, frames = 0;
    OutputMark dump, series;
    double wall = 0, render = 0, taken = -1e300;
  } good;
  auto keep_good = [&](double wall) {
    good.blob = backend.save();
    good.step = step;
    good.frames = video.frame_count();
    good.dump = dump.mark();
    good.series = series.mark();
    good.wall = wall;
    good.render = render_seconds;
    good.taken = wall;
  };
  auto checkpoint_now = [&](double wall) {
    dump.sync();
    series.sync();
    write_checkpoint(out, make_checkpoint(backend.save(), step, dump.mark(), series.mark(), video.frame_count(),
                                          wall, render_seconds));
  };

  Progress progress(ss.progress, backend.time());
  int status = kExitOk;
  int stop_signal = 0;
  std::string failure;               // message of a failed run
  nlohmann::ordered_json failure_j;  // the same, as fields
  std::uint64_t chunk = 200;
  double last_checkpoint = 0;
  try {
    auto guard = [&](bool with_overlap, const Diagnostics* d) -> bool {
      std::optional<GuardTrip> trip = check_state(state, m, backend.name(), limits);
      if (!trip && with_overlap) trip = check_overlap(state, m, backend.name(), d->max_overlap, limits);
      if (!trip) return true;
      failure = describe(*trip, state, step, backend.time(), backend.name());
      failure_j = {{"disc", trip->disc}, {"dump_id", trip->disc + 1}, {"step", step}, {"time", backend.time()},
                   {"backend", backend.name()}, {"what", trip->what}, {"likely_cause", trip->cause}};
      return false;
    };
    bool ok = true;
    if (!from) {
      const Diagnostics d0 = backend.take_diagnostics();
      ok = guard(true, &d0);
      if (ok) {
        if (video.is_open() || snapshot_due(0)) render_now(video.is_open(), snapshot_due(0));
        dump.write(dump_frame_text(0.0, 0, m, state));
        series.write(series_row(0.0, species_kinetics(state, m), d0, m.Lx, false, state, m));
      }
    }
    if (ok) keep_good(0.0);
    while (ok && step < total) {
      if (g_stop_signal != 0) {
        stop_signal = g_stop_signal;
        break;
      }
      auto next_multiple = [&](std::uint64_t every) { return (step / every + 1) * every; };
      std::uint64_t next =
          std::min({total, next_multiple(dump_every), next_multiple(series_every), step + chunk});
      if (video.is_open()) next = std::min(next, next_multiple(frame_every));
      const auto snap = std::upper_bound(snapshot_steps.begin(), snapshot_steps.end(), step);
      if (ss.video && snap != snapshot_steps.end()) next = std::min(next, *snap);
      const auto c0 = clock::now();
      backend.advance(next - step);
      // Aim at about 0.2 s of wall time per chunk: progress stays live and a
      // signal is answered within that.
      const double dtw = std::chrono::duration<double>(clock::now() - c0).count();
      chunk = std::max<std::uint64_t>(10, std::uint64_t(double(next - step) * 0.2 / std::max(dtw, 1e-4)));
      step = next;
      const bool at_series = step % series_every == 0 || step == total;
      const bool at_dump = step % dump_every == 0 || step == total;
      const bool at_frame = video.is_open() && step % frame_every == 0;
      const bool at_snapshot = snapshot_due(step);
      backend.read_state(state);
      Diagnostics d;
      if (at_series) d = backend.take_diagnostics();
      if (!guard(at_series, &d)) {
        ok = false;
        break;
      }
      if (at_frame || at_snapshot) render_now(at_frame, at_snapshot);
      if (at_series) series.write(series_row(backend.time(), species_kinetics(state, m), d, m.Lx, true, state, m));
      if (at_dump) dump.write(dump_frame_text(backend.time(), step, m, state));
      const double wall = wall_now();
      progress.update(backend.time(), s.duration, wall, double(step - step0) * double(n));
      if (wall - good.taken >= kLastGoodEvery) keep_good(wall);
      if (s.checkpoint_interval > 0 && wall - last_checkpoint >= s.checkpoint_interval && step < total) {
        checkpoint_now(wall);
        last_checkpoint = wall;
      }
    }
    if (!ok) {
      // Reproducible: the checkpoint of the last good state, from which
      // `trayseg resume` runs into the same failure, and the bad state itself.
      status = kExitFailure;
      std::ofstream bad(out / "failure_state.lammpstrj", std::ios::binary | std::ios::trunc);
      bad << dump_frame_text(backend.time(), step, m, state);
      if (!good.blob.empty()) {
        dump.sync();
        series.sync();
        write_checkpoint(out, make_checkpoint(good.blob, good.step, good.dump, good.series, good.frames, good.wall,
                                              good.render));
        failure_j["checkpoint_step"] = good.step;
        failure_j["reproduce"] = "trayseg resume " + out.string() + " (continues from step " +
                                 std::to_string(good.step) + " and meets the failure again; failure_state.lammpstrj "
                                 "holds the state that was refused)";
      }
    } else if (stop_signal != 0) {
      checkpoint_now(wall_now());
    }
  } catch (const std::exception& e) {
    status = kExitFailure;
    failure = std::string("the run stopped on an error at step ") + std::to_string(step) + ": " + e.what();
    failure_j = {{"step", step}, {"time", double(step) * dt}, {"backend", backend.name()}, {"what", e.what()}};
  }
  const double wall = wall_now();
  progress.finish(backend.time(), s.duration, wall, double(step - step0) * double(n));
  dump.close();
  series.close();
  const std::size_t video_frames = video.frame_count();
  const std::string codec = video.codec();
  video.close();
  if (!codec.empty()) videos.push_back(VideoPart{video_file, step0, video_frames});
  const bool completed = status == kExitOk && stop_signal == 0;
  if (completed) {
    // Nothing left to resume.
    for (const char* f : {kCheckpointFile, kCheckpointPrevFile}) fs::remove(out / f);
  }

  const bool interrupted = stop_signal != 0 && status == kExitOk;
  nlohmann::ordered_json j = summary_base(completed ? "completed" : interrupted ? "interrupted" : "failed");
  if (!failure.empty()) {
    j["failure"] = failure;
    j["failure_details"] = failure_j;
  }
  if (!completed)
    j["outputs"] = "partial: dump.lammpstrj and series.csv end at t = " + num(backend.time()) + " s of " +
                   num(s.duration) + " s";
  if (stop_signal) j["signal"] = signal_name(stop_signal);
  if (interrupted) j["resume"] = "trayseg resume " + out.string();
  j["steps"] = step;
  j["dt"] = dt;
  j["simulated_time"] = backend.time();
  j["wall_time"] = prior_wall + wall;
  j["wall_time_this_part"] = wall;
  j["init_wall_time"] = from ? from->init_wall_time : ss.init_seconds;
  j["parts"] = part;
  if (from) j["resumed_from"] = {{"checkpoint", ss.resumed_from}, {"step", step0}, {"time", double(step0) * dt}};
  j["discs"] = n;
  j["count_big"] = std::count(ss.init.species.begin(), ss.init.species.end(), 0);
  j["count_small"] = std::count(ss.init.species.begin(), ss.init.species.end(), 1);
  j["area_fraction_big"] = area_fraction(ss.init, 0, s.Lx, s.Ly);
  j["area_fraction_small"] = area_fraction(ss.init, 1, s.Lx, s.Ly);
  // Speed of the physics alone, this part: rendering and encoding time taken out.
  const double physics_wall = wall - render_seconds;
  j["particle_steps_per_second"] = physics_wall > 0 ? double(step - step0) * double(n) / physics_wall : 0.0;
  j["wall_seconds_per_simulated_second"] =
      backend.time() > 0 ? (prior_wall + wall) / backend.time() : 0.0;
  j["threads"] = backend.threads();  // those used: Box2D steps on one
  if (!codec.empty()) {
    j["video"] = {{"file", video_file}, {"codec", codec}, {"frames", video_frames},
                  {"fps", s.video_fps}, {"speedup", s.video_speedup}};
  }
  if (videos.size() > 1 || part > 1) {
    nlohmann::ordered_json parts = nlohmann::ordered_json::array();
    for (const VideoPart& v : videos)
      parts.push_back({{"file", v.file}, {"from_time", double(v.first_step) * dt}, {"frames", v.frames}});
    j["video_parts"] = parts;
    j["video_note"] = "each resumed part of the run has its own video, starting at the checkpoint it continues "
                      "from; join them with ffmpeg -f concat, or render the whole dump with trayseg render";
  }
  j["render_wall_time"] = prior_render + render_seconds;
  j["seed"] = s.seed;
  nlohmann::ordered_json v;
  for (const auto& [k, ver] : library_versions()) v[k] = ver;
  j["versions"] = v;
  try {
    write_json_atomically(out / "summary.json", j);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    status = kExitFailure;
  }
  if (!failure.empty()) {
    std::cerr << "error: " << failure << "\n";
    if (failure_j.contains("reproduce")) std::cerr << "to reproduce: " << std::string(failure_j["reproduce"]) << "\n";
  }
  if (interrupted) {
    std::cerr << "interrupted by " << signal_name(stop_signal) << " at step " << step << " (t = " << num(backend.time())
              << " s); checkpoint written; continue with: trayseg resume " << out.string() << "\n";
    return 128 + stop_signal;
  }
  std::cerr << (status == kExitOk ? "wrote " : "partial outputs (status \"failed\" in summary.json): ") << out.string()
            << "/{scenario.toml,dump.lammpstrj,series.csv,summary.json" << (codec.empty() ? "" : "," + video_file);
  for (const std::string& f : snapshots_written) std::cerr << "," << f;
  std::cerr << "}\n";
  return status;
}

}  // namespace

Scenario load_for_output(const std::string& file, const std::vector<std::string>& overrides,
                         const fs::path& out, bool force) {
  std::vector<std::string> warnings;
  Scenario s = load_scenario(file, overrides, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  check_output_folder(out, force);
  return s;
}

void check_output_folder(const fs::path& out, bool force) {
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)) && !force)
    throw ScenarioError("--out " + out.string() +
                        ": exists and is not an empty folder; choose another or pass --force");
  if (fs::exists(out) && !fs::is_directory(out))
    throw ScenarioError("--out " + out.string() + ": exists and is not a folder");
  if (!fs::exists(out)) {
    // Whether it can be made: make it, then remove what was made (the
    // outermost folder that was missing, and so everything in it).
    fs::path top = fs::absolute(out).lexically_normal();
    if (top.filename().empty()) top = top.parent_path();  // a trailing '/'
    while (top.has_parent_path() && top.parent_path() != top && !fs::exists(top.parent_path()))
      top = top.parent_path();
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw ScenarioError("--out " + out.string() + ": the folder cannot be made (" + ec.message() + ")");
    fs::remove_all(top, ec);
  }
}

void refuse_initial_state(const Scenario& s, const DiscState& init, const std::string& backend, GuardTrip t) {
  t.cause = s.init_kind == "file" ? "the dump holds it; choose another init.file or init.frame"
                                  : "a defect of the initial packing; please report it";
  throw ScenarioError(s.where() + ": the initial state" +
                      (s.init_kind == "file" ? " (init.file = \"" + s.init_file + "\")" : std::string()) +
                      " is refused: " + describe(t, init, 0, 0.0, backend));
}

void check_initial_state(const Scenario& s, const DiscState& init, const std::string& backend) {
  if (const auto t = check_state(init, s.model(), backend, guard_limits(s.init_max_overlap)))
    refuse_initial_state(s, init, backend, *t);
}

int run_command(const RunOptions& o) {
  using clock = std::chrono::steady_clock;
  // 1. Everything that can refuse the input happens before the folder exists.
  Session ss;
  ss.threads = resolve_threads(o.threads);
  ss.out = o.out.empty() ? fs::path("runs") / fs::path(o.scenario).stem() : fs::path(o.out);
  ss.progress = o.progress;
  ss.video = o.video;
  ss.force = o.force;
  const auto t_init = clock::now();
  try {
    ss.s = load_for_output(o.scenario, o.overrides, ss.out, o.force);
    // A dense start takes seconds to pack: say what is happening.
    if (ss.progress && ss.s.init_kind != "file") std::cerr << "packing the initial state (init.kind = " << ss.s.init_kind << ")\n";
    ss.init = build_initial_state(ss.s);
    // An initial state the guard refuses (a hostile init.file) is bad input.
    const std::string name = ss.s.backend;
    check_initial_state(ss.s, ss.init, name);
    ss.backend = make_backend(ss.s, ss.init, ss.threads);
    if (const auto t = check_overlap(ss.init, ss.backend->model(), name, ss.backend->take_diagnostics().max_overlap,
                                     guard_limits(ss.s.init_max_overlap)))
      refuse_initial_state(ss.s, ss.init, name, *t);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  ss.init_seconds = std::chrono::duration<double>(clock::now() - t_init).count();
  ss.scenario_source = ss.s.source;
  ss.scenario_toml = ss.s.to_toml();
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
    ss.threads = resolve_threads(o.threads);
    ss.backend = make_backend(ss.s, c.init, ss.threads);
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
  ss.init = c.init;
  ss.out = dir;
  ss.progress = o.progress;
  ss.video = c.video && o.video;
  ss.resumed_from = file.string();
  ss.resumed = std::move(c);
  return execute(ss);
}

}  // namespace trayseg
