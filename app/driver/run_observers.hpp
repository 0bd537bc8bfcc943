// The observers of `trayseg run` and `trayseg resume`: what a run writes
// into its folder as the Simulation advances (dump, series, video and
// snapshots, checkpoints). Each is attached to the run's Simulation.
#pragma once

#include "app/driver/simulation.hpp"
#include "app/io/checkpoint.hpp"
#include "app/io/scenario.hpp"
#include "app/io/tracked_file.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace trayseg {

// Frame options from the scenario's [video] keys.
RenderOptions render_options(const Scenario& s);

// dump.lammpstrj: a frame at every sample of its cadence and at the end.
class DumpWriter final : public Observer {
 public:
  DumpWriter(TrackedFile& file, const Model& m, Cadence c) : file_(file), m_(m), cadence_(c) {}
  std::uint64_t next_sample(std::uint64_t step) const override { return cadence_.next_after(step); }
  bool samples_at_end() const override { return true; }
  void sample(const Frame& f) override;

 private:
  TrackedFile& file_;
  const Model& m_;
  Cadence cadence_;
};

// series.csv: a row at every sample of its cadence and at the end, with the
// diagnostics (wall pressure) of the interval since the last row.
class SeriesWriter final : public Observer {
 public:
  SeriesWriter(TrackedFile& file, const Model& m, Cadence c) : file_(file), m_(m), cadence_(c) {}
  std::uint64_t next_sample(std::uint64_t step) const override { return cadence_.next_after(step); }
  bool samples_at_end() const override { return true; }
  bool wants_diagnostics() const override { return true; }
  void sample(const Frame& f) override;

 private:
  TrackedFile& file_;
  const Model& m_;
  Cadence cadence_;
};

// video.mp4 (a frame at every sample of its cadence while the video is
// open) and the PNG snapshots at the scenario's snapshot steps.
class VideoWriter final : public Observer {
 public:
  VideoWriter(VideoSink& video, const Model& m, RenderOptions options, Cadence frames,
              std::vector<std::uint64_t> snapshot_steps, std::filesystem::path folder);
  std::uint64_t next_sample(std::uint64_t step) const override;
  void sample(const Frame& f) override;
  double render_seconds() const { return render_seconds_; }  // wall time rendering and encoding (s)
  const std::vector<std::string>& snapshots_written() const { return snapshots_; }

 private:
  VideoSink& video_;
  const Model& m_;
  RenderOptions options_;
  Cadence frames_;
  std::vector<std::uint64_t> snapshot_steps_;  // sorted
  std::filesystem::path folder_;
  double render_seconds_ = 0;
  std::vector<std::string> snapshots_;
};

// checkpoint.bin every checkpoint.interval s of wall time, and the last
// state that passed the guard kept in memory (refreshed at most every
// kLastGoodEvery), so that a failure writes a checkpoint just before it.
class Checkpointer final : public Observer {
 public:
  // make(blob, step, dump mark, series mark, video frames, wall, render wall) -> the checkpoint
  using Make = std::function<Checkpoint(std::vector<std::uint8_t>, std::uint64_t, const OutputMark&,
                                        const OutputMark&, std::uint64_t, double, double)>;
  Checkpointer(Backend& backend, std::filesystem::path folder, TrackedFile& dump, TrackedFile& series,
               const VideoSink& video, const VideoWriter& frames, double interval, std::uint64_t total,
               std::function<double()> wall_now, Make make);
  std::uint64_t next_sample(std::uint64_t) const override { return kNever; }
  void sample(const Frame&) override {}
  void checked(const Frame& f) override;
  // The state now (after the guard passed it) is the last good one.
  void keep_good();
  // A checkpoint of the state now.
  void write_now();
  // A checkpoint of the last good state; false if there is none.
  bool write_last_good();
  std::uint64_t last_good_step() const { return good_.step; }

  static constexpr double kLastGoodEvery = 0.2;  // wall time between refreshes of the last good state (s)

 private:
  struct LastGood {
    std::vector<std::uint8_t> blob;
    std::uint64_t step = 0, frames = 0;
    OutputMark dump, series;
    double wall = 0, render = 0, taken = -1e300;
  };
  Backend& backend_;
  std::filesystem::path folder_;
  TrackedFile &dump_, &series_;
  const VideoSink& video_;
  const VideoWriter& frames_;
  double interval_;
  std::uint64_t total_;
  std::function<double()> wall_now_;
  Make make_;
  LastGood good_;
  double last_checkpoint_ = 0;
};

}  // namespace trayseg
