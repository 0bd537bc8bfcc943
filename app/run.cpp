#include "run.hpp"

#include "dump.hpp"
#include "initial_state.hpp"
#include "observables.hpp"
#include "box2d_backend.hpp"
#include "progress.hpp"
#include "video.hpp"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <box2d/b2_common.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>
#include <toml++/toml.h>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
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
      throw ScenarioError(s.source + ": [box2d]: " + e.what());
    }
  }
  throw ScenarioError(s.source + ": key 'run.backend' = \"" + s.backend + "\": no such backend");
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
      {"openmp", std::to_string(_OPENMP)},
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

struct SeriesWriter {
  std::ofstream out;
  explicit SeriesWriter(const fs::path& p) : out(p) {
    out << "t,ke_big,ke_small,kT_big,kT_small,max_overlap_over_D,wall_pressure\n";
  }
  // wall_pressure: mean normal force per unit wall length over the last interval (dyn/cm).
  void row(double t, const std::array<SpeciesKinetics, kSpeciesCount>& k, const Diagnostics& d,
           double Lx, bool have_interval) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,", t, k[0].kinetic_energy,
                  k[1].kinetic_energy, k[0].kT, k[1].kT, d.max_overlap);
    out << buf;
    if (have_interval) {
      std::snprintf(buf, sizeof buf, "%.9g", (d.wall_force_bottom + d.wall_force_top) / (2 * Lx));
      out << buf;
    }
    out << "\n";
  }
};

}  // namespace

Scenario load_for_output(const std::string& file, const std::vector<std::string>& overrides,
                         const fs::path& out, bool force) {
  std::vector<std::string> warnings;
  Scenario s = load_scenario(file, overrides, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)) && !force)
    throw ScenarioError("--out " + out.string() +
                        ": exists and is not an empty folder; choose another or pass --force");
  return s;
}

int run_command(const RunOptions& o) {
  using clock = std::chrono::steady_clock;
  // 1. Everything that can refuse the input happens before the folder exists.
  Scenario s;
  DiscState init;
  std::unique_ptr<Backend> backend;
  const int threads = resolve_threads(o.threads);
  fs::path out = o.out.empty() ? fs::path("runs") / fs::path(o.scenario).stem() : fs::path(o.out);
  const auto t_init = clock::now();
  try {
    s = load_for_output(o.scenario, o.overrides, out, o.force);
    init = build_initial_state(s);
    backend = make_backend(s, init, threads);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const double init_seconds = std::chrono::duration<double>(clock::now() - t_init).count();

  // 2. Outputs.
  fs::create_directories(out);
  {
    std::ofstream f(out / "scenario.toml");
    f << s.to_toml();
  }
  std::ofstream dump(out / "dump.lammpstrj");
  SeriesWriter series(out / "series.csv");

  const Model& m = backend->model();
  const double dt = m.dt;  // run.dt, or box2d.dt for the Box2D backend (s)
  const std::uint64_t total = std::uint64_t(std::llround(s.duration / dt));
  const std::uint64_t dump_every = std::max<std::uint64_t>(1, std::llround(s.dump_interval / dt));
  const std::uint64_t series_every =
      std::max<std::uint64_t>(1, std::llround(s.series_interval / dt));
  const std::size_t n = init.size();

  const std::uint64_t frame_every =
      std::max<std::uint64_t>(1, std::llround(s.video_frame_interval() / dt));
  std::vector<std::uint64_t> snapshot_steps;
  for (double t : s.video_snapshots) snapshot_steps.push_back(std::uint64_t(std::llround(t / dt)));
  std::sort(snapshot_steps.begin(), snapshot_steps.end());

  DiscState state;
  backend->read_state(state);
  RenderOptions ropt = render_options(s);
  ropt.overlay_text = settings_text(backend->name(), m, state);
  VideoSink video;
  double render_seconds = 0;
  auto render_now = [&](bool to_video, bool snapshot) {
    const auto r0 = clock::now();
    const cv::Mat frame = render_frame(state, m, backend->time(), ropt);
    if (to_video) video.add(frame);
    if (snapshot) write_png((out / snapshot_name(double(backend->step_count()) * dt)).string(), frame);
    render_seconds += std::chrono::duration<double>(clock::now() - r0).count();
  };
  if (o.video) {
    try {
      const std::string codec = video.open((out / "video.mp4").string(), s.video_fps,
                                           frame_layout(m.Lx, m.Ly, ropt).size);
      if (codec != "avc1")
        std::cerr << "warning: H.264 (avc1) is not available; video.mp4 is written as " << codec << "\n";
    } catch (const std::exception& e) {
      std::cerr << "warning: no video: " << e.what() << "\n";
    }
  }
  auto snapshot_due = [&](std::uint64_t st) {
    return o.video && std::binary_search(snapshot_steps.begin(), snapshot_steps.end(), st);
  };
  if (video.is_open() || snapshot_due(0)) render_now(video.is_open(), snapshot_due(0));
  write_dump_frame(dump, 0.0, 0, m.Lx, m.Ly, state);
  series.row(0.0, species_kinetics(state, m), backend->take_diagnostics(), m.Lx, false);

  Progress progress(o.progress);
  const auto t0 = clock::now();
  std::uint64_t step = 0, chunk = 200;
  int status = kExitOk;
  std::string failure;
  while (step < total) {
    auto next_multiple = [&](std::uint64_t every) { return (step / every + 1) * every; };
    std::uint64_t next = std::min({total, next_multiple(dump_every), next_multiple(series_every),
                                   step + chunk});
    if (video.is_open()) next = std::min(next, next_multiple(frame_every));
    const auto snap = std::upper_bound(snapshot_steps.begin(), snapshot_steps.end(), step);
    if (o.video && snap != snapshot_steps.end()) next = std::min(next, *snap);
    const auto c0 = clock::now();
    backend->advance(next - step);
    // Aim at about 0.2 s of wall time per chunk, so that progress stays live.
    const double dtw = std::chrono::duration<double>(clock::now() - c0).count();
    chunk = std::max<std::uint64_t>(10, std::uint64_t(double(next - step) * 0.2 / std::max(dtw, 1e-4)));
    step = next;
    const bool at_series = step % series_every == 0 || step == total;
    const bool at_dump = step % dump_every == 0 || step == total;
    const bool at_frame = video.is_open() && step % frame_every == 0;
    const bool at_snapshot = snapshot_due(step);
    if (at_series || at_dump || at_frame || at_snapshot) backend->read_state(state);
    if (at_frame || at_snapshot) render_now(at_frame, at_snapshot);
    if (at_series) {
      const auto k = species_kinetics(state, m);
      series.row(backend->time(), k, backend->take_diagnostics(), m.Lx, true);
      if (!std::isfinite(k[0].kinetic_energy + k[1].kinetic_energy)) {
        failure = "the kinetic energy is not finite at step " + std::to_string(step) +
                  " (t = " + std::to_string(backend->time()) + " s): the integration blew up; " +
                  "a smaller run.dt fixes this";
        status = kExitFailure;
        break;
      }
    }
    if (at_dump) write_dump_frame(dump, backend->time(), step, m.Lx, m.Ly, state);
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    progress.update(backend->time(), s.duration, wall, double(step) * double(n));
  }
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  progress.finish(backend->time(), s.duration, wall, double(step) * double(n));
  dump.close();
  series.out.close();
  const std::size_t video_frames = video.frame_count();
  const std::string codec = video.codec();
  video.close();

  nlohmann::ordered_json j;
  j["scenario"] = s.source;
  j["backend"] = backend->name();
  j["status"] = status == kExitOk ? "completed" : "failed";
  if (!failure.empty()) j["failure"] = failure;
  j["steps"] = step;
  j["dt"] = dt;
  j["simulated_time"] = backend->time();
  j["wall_time"] = wall;
  j["init_wall_time"] = init_seconds;
  j["discs"] = n;
  j["count_big"] = std::count(init.species.begin(), init.species.end(), 0);
  j["count_small"] = std::count(init.species.begin(), init.species.end(), 1);
  j["area_fraction_big"] = area_fraction(init, 0, s.Lx, s.Ly);
  j["area_fraction_small"] = area_fraction(init, 1, s.Lx, s.Ly);
  // Speed of the physics alone: rendering and encoding time taken out.
  const double physics_wall = wall - render_seconds;
  j["particle_steps_per_second"] = physics_wall > 0 ? double(step) * double(n) / physics_wall : 0.0;
  j["wall_seconds_per_simulated_second"] = backend->time() > 0 ? wall / backend->time() : 0.0;
  j["threads"] = threads;
  if (!codec.empty()) {
    j["video"] = {{"file", "video.mp4"}, {"codec", codec}, {"frames", video_frames},
                  {"fps", s.video_fps}, {"speedup", s.video_speedup}};
  }
  j["render_wall_time"] = render_seconds;
  j["seed"] = s.seed;
  nlohmann::ordered_json v;
  for (const auto& [k, ver] : library_versions()) v[k] = ver;
  j["versions"] = v;
  std::ofstream(out / "summary.json") << j.dump(2) << "\n";
  if (!failure.empty()) std::cerr << "error: " << failure << "\n";
  std::cerr << "wrote " << out.string() << "/{scenario.toml,dump.lammpstrj,series.csv,summary.json"
            << (codec.empty() ? "" : ",video.mp4") << "}\n";
  return status;
}

}  // namespace trayseg
