#include "app/io/run_folder.hpp"

#include "app/io/dump.hpp"
#include "render/video.hpp"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace trayseg {

namespace fs = std::filesystem;

std::string run_folder_scenario(const std::string& dir) {
  const fs::path sc = fs::path(dir) / "scenario.toml";
  if (!fs::is_regular_file(sc))
    throw RenderInputError(sc.string() + ": no such file (a run folder of `trayseg run` holds it)");
  return sc.string();
}

namespace {

struct RunInfo {
  TrayDrive drive;
  double dt = 0, Gamma = 0;
  std::string backend;
};

RunInfo read_run_info(const fs::path& dir) {
  const fs::path sc = run_folder_scenario(dir.string());
  toml::table t;
  try {
    t = toml::parse_file(sc.string());
  } catch (const toml::parse_error& e) {
    throw RenderInputError(sc.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                           std::string(e.description()));
  }
  auto real = [&](const char* key) {
    const auto v = t.at_path(key).value<double>();
    if (!v || !std::isfinite(*v))
      throw RenderInputError(sc.string() + ": key '" + key + "' is missing or not a number");
    return *v;
  };
  RunInfo info;
  info.drive.amplitude = real("tray.amplitude");
  info.drive.frequency = real("tray.frequency");
  info.dt = real("run.dt");
  info.Gamma = real("noise.Gamma");
  info.backend = t.at_path("run.backend").value_or(std::string("?"));
  const fs::path sum = dir / "summary.json";
  if (fs::is_regular_file(sum)) {
    try {
      std::ifstream in(sum);
      const auto j = nlohmann::json::parse(in);
      if (j.contains("backend") && j["backend"].is_string()) info.backend = j["backend"];
    } catch (const nlohmann::json::exception& e) {
      throw RenderInputError(sum.string() + ": " + e.what());
    }
  }
  return info;
}

}  // namespace

void check_render_video_name(const std::string& name) {
  const fs::path p(name);
  const std::string file = p.filename().string();
  auto refuse = [&](const std::string& why) {
    throw RenderInputError("--video '" + name + "': " + why +
                           "; allowed: a file name ending in .mp4 inside the run folder, other than video.mp4 "
                           "and video_part<k>.mp4 (default render.mp4)");
  };
  if (name.empty() || file != name || file == "." || file == "..") refuse("not a plain file name");
  if (p.extension() != ".mp4" || file.size() <= 4) refuse("does not end in .mp4");
  if (file == "video.mp4" || file.rfind("video_part", 0) == 0) refuse("the run writes that video itself");
}

RunRenderResult render_run_folder(const std::string& dir_name, const RunRenderOptions& o) {
  using clock = std::chrono::steady_clock;
  const fs::path dir(dir_name);
  if (o.stride < 1) throw std::invalid_argument("render: stride must be >= 1");
  const RunInfo info = read_run_info(dir);
  const fs::path dump = dir / "dump.lammpstrj";
  if (!fs::is_regular_file(dump))
    throw RenderInputError(dump.string() + ": no such file (a run folder holds dump.lammpstrj)");
  std::vector<DumpFrame> frames;
  try {
    frames = read_dump(dump.string());
  } catch (const std::runtime_error& e) {
    throw RenderInputError(e.what());
  }
  if (frames.empty()) throw RenderInputError(dump.string() + ": no frames");
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (frames[i].Lx != frames[0].Lx || frames[i].Ly != frames[0].Ly)
      throw RenderInputError(dump.string() + ": frame " + std::to_string(i) +
                             " has another box than frame 0; one video needs one tray");

  RunRenderResult res;
  const double Lx = frames[0].Lx, Ly = frames[0].Ly;
  const FrameLayout layout = frame_layout(Lx, Ly, o.frame);
  res.size = layout.size;
  VideoSink sink;
  if (!o.video.empty()) {
    res.video_path = (dir / o.video).string();
    res.codec = sink.open(res.video_path, o.fps, layout.size);
  }
  RenderOptions fo = o.frame;
  cv::Mat img;
  double render_seconds = 0;
  for (std::size_t i = 0; i < frames.size(); i += o.stride) {
    const DumpFrame& f = frames[i];
    const double t = std::isnan(f.time) ? double(f.step) * info.dt : f.time;
    if (o.frame.overlay_text.empty())
      fo.overlay_text = settings_text(info.backend, Lx, Ly, info.drive, info.Gamma, f.discs);
    const auto c0 = clock::now();
    render_frame_into(img, f.discs, Lx, Ly, info.drive, t, fo);
    render_seconds += std::chrono::duration<double>(clock::now() - c0).count();
    if (sink.is_open()) sink.add(img);
    ++res.frames;
  }
  sink.close();
  if (!o.snapshot.empty()) {
    res.snapshot_path = (dir / o.snapshot).string();
    write_png(res.snapshot_path, img);
  }
  res.ms_per_frame = 1e3 * render_seconds / double(res.frames);
  return res;
}

}  // namespace trayseg
