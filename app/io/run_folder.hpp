// A whole run folder (dump.lammpstrj + scenario.toml [+ summary.json]) to video.
#pragma once

#include "render/renderer.hpp"

#include <cstddef>
#include <stdexcept>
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

// Input a render cannot use, which is bad input (exit 2): a run folder
// without a readable scenario.toml or dump.lammpstrj, a dump without frames
// or whose frames have two boxes, a video name refused by
// check_render_video_name.
struct RenderInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// DIR/scenario.toml, the resolved scenario of a run folder; throws
// RenderInputError when there is none.
std::string run_folder_scenario(const std::string& dir);

// The name `trayseg render --video` may write inside the run folder: a plain
// file name (no folder part) ending in .mp4, and not one of the run's own
// videos (video.mp4, video_part<k>.mp4), which a render must never replace.
// Throws RenderInputError saying what is allowed.
void check_render_video_name(const std::string& name);

// Renders DIR/dump.lammpstrj into DIR/<video>. The drive (tray.amplitude,
// tray.frequency), run.dt (for frames without ITEM: TIME) and noise.Gamma come
// from DIR/scenario.toml; the backend name from DIR/summary.json, or
// run.backend when the run has no summary yet. Lx and Ly come from the dump.
// Each frame equals render_frame(state, Lx, Ly, drive, t, options.frame) with
// overlay_text = settings_text(backend, Lx, Ly, drive, Gamma, state) when the
// caller left it empty. Throws RenderInputError (a std::runtime_error) for
// unusable input and std::runtime_error for a video that cannot be written,
// each naming the file at fault.
RunRenderResult render_run_folder(const std::string& dir, const RunRenderOptions& options = {});

}  // namespace trayseg
