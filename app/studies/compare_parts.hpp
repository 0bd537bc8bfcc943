// The parts of `trayseg compare` (compare.hpp) its source files share:
// the lanes that run the two Simulations side by side and the timeline of
// their common stops (compare_lanes.cpp), the samples and the report
// (compare_report.cpp), the videos (compare_video.cpp).
#pragma once

#include "app/driver/simulation.hpp"
#include "app/io/scenario.hpp"
#include "app/studies/compare.hpp"
#include "physics/analysis/analysis.hpp"
#include "physics/box2d/box2d_backend.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace trayseg::compare_detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------
// Lanes and timeline (compare_lanes.cpp)

// One backend's Simulation on its own thread: go(target) runs it until that
// step, where the driver's guard checks the state; wait() returns the Outcome.
class Lane {
 public:
  Lane(std::unique_ptr<Backend> backend, const SimulationOptions& options);
  Lane(const Lane&) = delete;
  Lane& operator=(const Lane&) = delete;
  ~Lane();
  // The first frame (Simulation::start), on the calling thread, before any go().
  Outcome start() { return sim_.start(); }
  void go(std::uint64_t target);
  // The outcome of the last go(); rethrows an exception of the lane's thread.
  Outcome wait();
  // Only while the lane is idle (after wait()).
  Simulation& sim() { return sim_; }
  const Simulation& sim() const { return sim_; }
  const DiscState& state() const { return sim_.state(); }

 private:
  void loop();

  Simulation sim_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::uint64_t target_ = 0;
  bool pending_ = false, quit_ = false;
  Outcome outcome_;
  std::exception_ptr error_;
  std::thread thread_;  // last: started once everything above exists
};

// A stop both backends make: a simulated time and the step of each backend
// that stands for it.
struct Stop {
  double t = 0;                    // the nominal time (s)
  std::uint64_t ref = 0, b2d = 0;  // steps_of(t, dt) of each backend (steps)
  bool last = false;               // the end of the run
  std::vector<char> due;           // per stream: one of its events is at this stop
};

// The common stops of the two backends: streams of events at nominal times
// k * interval (k = 1, 2, ...; t = 0 is the start) and the end of the run.
// A backend reaches time t at steps_of(t, its dt). With one common step
// (same_step) an interval is a whole number of steps, max(1,
// steps_of(interval, dt)) as Cadence counts it, and both backends stop at
// the same steps, exactly at the nominal times. Events of several streams
// that fall on the same steps of both backends are one stop.
class Timeline {
 public:
  Timeline(bool same_step, double dt_ref, double dt_b2d, double duration);
  std::size_t add(double interval);  // a stream; its index in Stop::due
  void drop(std::size_t stream);     // no more events of it
  bool done() const { return done_; }
  Stop first() const;                // t = 0: every stream is due
  Stop next();                       // the next stop (the last has Stop::last)
  double interval(std::size_t stream) const;  // (s) as the stream samples it
  double end_time() const { return end_; }    // (s)

 private:
  struct Stream {
    std::uint64_t every = 1;  // events every `every` units (units)
    double unit = 0;          // (s): the common step, or the interval itself
    std::uint64_t k = 1;      // the next event
    bool on = true;
    double time() const { return double(k * every) * unit; }
  };
  bool same_step_;
  double dt_ref_, dt_b2d_, end_;
  std::vector<Stream> streams_;
  bool done_ = false;
};

// ---------------------------------------------------------------------------
// Samples and the report (compare_report.cpp)

// Observables of one backend at one sample.
struct Obs {
  double kT_big = 0, kT_small = 0, kT_ratio = kNaN;
  double order = kNaN;
  int m_star = 0;
  double Sx_peak = 0, Sy_peak = 0;
};

struct Sample {
  double t = 0;                    // nominal time (s)
  double t_ref = 0, t_b2d = 0;     // the times of the backends' states (s)
  double dr_mean = 0, dr_max = 0;  // D_b
  Obs ref, b2d;
};

Obs observe(const DiscState& d, const Model& m, const SegregationOptions& seg);
std::string csv_header();
std::string csv_row(const Sample& x);

// The samples so far and the first times the mean position difference
// passed the threshold and the milestones.
struct SampleLog {
  explicit SampleLog(double threshold);
  void add(const Sample& x);

  double threshold;  // D_b
  std::vector<Sample> samples;
  double t_decor = kNaN;  // (s)
  std::vector<double> milestones = {1e-3, 1e-2, 1e-1, 1.0};  // D_b
  std::vector<double> milestone_t;                           // (s)
};

// How the comparison ended (as `trayseg run` ends).
struct Ending {
  int status = 0;                    // exit code: 0, 1 (guard stop or error), 128 + signal
  int signal = 0;                    // interrupted by this signal
  std::string failure;               // the message after "error: "
  nlohmann::ordered_json failure_j;  // the same as fields
};

// Everything compare.json reports.
struct ReportInput {
  const CompareOptions* options = nullptr;
  const Scenario* scenario = nullptr;   // with the overrides, as the user gave it
  const CompareSteps* steps = nullptr;
  const std::vector<std::string>* reference_warnings = nullptr;
  const DiscState* init = nullptr;
  const SampleLog* log = nullptr;
  const Ending* ending = nullptr;
  const Simulation* ref = nullptr;
  const Simulation* b2d = nullptr;
  double reference_skin = 0;            // (cm)
  Box2DOptions box2d;
  double simulated_time = 0;            // the last stop both backends passed (s)
  double sample_interval = 0;           // (s)
  double wall = 0, init_wall = 0, render_wall = 0, analysis_wall = 0;  // (s)
  nlohmann::ordered_json outputs;       // files written
};

nlohmann::ordered_json compare_report(const ReportInput& in);

// compare.gp: compare.png from compare.csv.
struct FigureInput {
  std::string heading;
  bool one_noise_history = true;  // else no threshold and no decorrelation time: they mean nothing
  double duration = 0;        // x range (s)
  double threshold = 0.5;     // D_b
  double t_decor = kNaN;      // (s); NaN: none marked
  double kT_noise_ratio = 1;  // mu_s / mu_b
};
std::string figure_script(const FigureInput& f);

// ---------------------------------------------------------------------------
// Videos (compare_video.cpp)

// compare.mp4 (the two backends side by side, or stacked when side by side
// would be wider than 1920 px) and compare_overlay.mp4 (Box2D's discs as
// black rings over the reference's filled ones).
class CompareVideos {
 public:
  // Opens those asked for; a failure to open is a warning and no video.
  CompareVideos(const Scenario& s, const Model& m, const std::filesystem::path& out, bool video, bool overlay);
  void pair(double t, const Model& mr, const DiscState& ref, const std::string& ref_label, const Model& mb,
            const DiscState& b2d, const std::string& b2d_label);
  void overlay(double t, const Model& m, const DiscState& ref, const DiscState& b2d, const PositionDifference& pd,
               double Db);
  bool video_open() const { return video_.is_open(); }
  bool overlay_open() const { return overlay_.is_open(); }
  // Closes both; their compare.json entries.
  nlohmann::ordered_json close(double overlay_speedup);
  double render_seconds() const { return render_seconds_; }  // (s)

 private:
  RenderOptions ropt_, oopt_;
  FrameLayout layout_;
  bool stacked_ = false;
  double fps_ = 25, speedup_ = 5;
  VideoSink video_, overlay_;
  double render_seconds_ = 0;
};

}  // namespace trayseg::compare_detail
