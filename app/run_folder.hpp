// A whole run folder (dump.lammpstrj + scenario.toml [+ summary.json]) to video.
#pragma once

#include "renderer.hpp"

#include <cstddef>
#include <string>

namespace trayseg {

struct RunRenderOptions {
  RenderOptions frame;                      // overlay_text "" = settings_text(backend, ...)
  double fps = 12;                          // video frames per second, one dump frame each (1/s)
  std::size_t stride = 1;                   // use dump frames 0, stride, 2 stride, ... (1)
  std::string video = "video.mp4";          // file name inside the folder ("" = no video)
  std::string snapshot = "last_frame.png";  // PNG of the last frame rendered ("" = none)
};

struct RunRenderResult {
  std::size_t frames = 0;      // frames rendered (= video frames written)
  std::string codec;           // fourcc the video was written with: "avc1" or "mp4v"
  std::string video_path;      // "" when no video was asked for
  std::string snapshot_path;   // "" when no snapshot was asked for
  cv::Size size;               // frame size (px)
  double ms_per_frame = 0;     // wall time of render_frame alone, mean (ms)
};

// Renders DIR/dump.lammpstrj into DIR/<video>. The drive (tray.amplitude,
// tray.frequency), run.dt (for frames without ITEM: TIME) and noise.Gamma come
// from DIR/scenario.toml; the backend name from DIR/summary.json, or
// run.backend when the run has no summary yet. Lx and Ly come from the dump.
// Each frame equals render_frame(state, Lx, Ly, drive, t, options.frame) with
// overlay_text = settings_text(backend, Lx, Ly, drive, Gamma, state) when the
// caller left it empty. Throws std::runtime_error naming the file at fault.
RunRenderResult render_run_folder(const std::string& dir, const RunRenderOptions& options = {});

}  // namespace trayseg
