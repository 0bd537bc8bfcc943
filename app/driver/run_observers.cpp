#include "app/driver/run_observers.hpp"

#include "app/io/dump.hpp"
#include "app/io/series.hpp"

#include <algorithm>
#include <cstdio>

namespace trayseg {

namespace fs = std::filesystem;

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

void DumpWriter::sample(const Frame& f) { file_.write(dump_frame_text(f.time, f.step, m_.Lx, m_.Ly, *f.state)); }

void SeriesWriter::sample(const Frame& f) {
  file_.write(series_row(f.time, *f.diagnostics, !f.first, *f.state, m_));
}

namespace {

std::string snapshot_name(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "snapshot_%gs.png", t);
  return buf;
}

}  // namespace

VideoWriter::VideoWriter(VideoSink& video, const Model& m, RenderOptions options, Cadence frames,
                         std::vector<std::uint64_t> snapshot_steps, fs::path folder)
    : video_(video), m_(m), options_(std::move(options)), frames_(frames),
      snapshot_steps_(std::move(snapshot_steps)), folder_(std::move(folder)) {
  std::sort(snapshot_steps_.begin(), snapshot_steps_.end());
}

std::uint64_t VideoWriter::next_sample(std::uint64_t step) const {
  std::uint64_t next = video_.is_open() ? frames_.next_after(step) : kNever;
  const auto snap = std::upper_bound(snapshot_steps_.begin(), snapshot_steps_.end(), step);
  if (snap != snapshot_steps_.end()) next = std::min(next, *snap);
  return next;
}

void VideoWriter::sample(const Frame& f) {
  const bool to_video = video_.is_open() && (f.first || frames_.due(f.step));
  const bool snapshot = std::binary_search(snapshot_steps_.begin(), snapshot_steps_.end(), f.step);
  if (!to_video && !snapshot) return;
  const auto r0 = std::chrono::steady_clock::now();
  const cv::Mat frame = render_frame(*f.state, m_, f.time, options_);
  if (to_video) video_.add(frame);
  if (snapshot) {
    snapshots_.push_back(snapshot_name(double(f.step) * m_.dt));
    write_png((folder_ / snapshots_.back()).string(), frame);
  }
  render_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
}

Checkpointer::Checkpointer(Backend& backend, fs::path folder, TrackedFile& dump, TrackedFile& series,
                           const VideoSink& video, const VideoWriter& frames, double interval, std::uint64_t total,
                           std::function<double()> wall_now, Make make)
    : backend_(backend), folder_(std::move(folder)), dump_(dump), series_(series), video_(video), frames_(frames),
      interval_(interval), total_(total), wall_now_(std::move(wall_now)), make_(std::move(make)) {}

void Checkpointer::keep_good() {
  const double wall = wall_now_();
  good_.blob = backend_.save();
  good_.step = backend_.step_count();
  good_.frames = video_.frame_count();
  good_.dump = dump_.mark();
  good_.series = series_.mark();
  good_.wall = wall;
  good_.render = frames_.render_seconds();
  good_.taken = wall;
}

void Checkpointer::write_now() {
  dump_.sync();
  series_.sync();
  write_checkpoint(folder_, make_(backend_.save(), backend_.step_count(), dump_.mark(), series_.mark(),
                                  video_.frame_count(), wall_now_(), frames_.render_seconds()));
}

bool Checkpointer::write_last_good() {
  if (good_.blob.empty()) return false;
  dump_.sync();
  series_.sync();
  write_checkpoint(folder_, make_(good_.blob, good_.step, good_.dump, good_.series, good_.frames, good_.wall,
                                  good_.render));
  return true;
}

void Checkpointer::checked(const Frame& f) {
  const double wall = wall_now_();
  if (wall - good_.taken >= kLastGoodEvery) keep_good();
  if (interval_ > 0 && wall - last_checkpoint_ >= interval_ && f.step < total_) {
    write_now();
    last_checkpoint_ = wall;
  }
}

}  // namespace trayseg
