// `trayseg compare` (compare.hpp): the input checks, the run of the two
// backends to their common stops, the ending and the outputs.
#include "app/studies/compare.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"
#include "app/driver/progress.hpp"
#include "app/driver/run.hpp"
#include "app/driver/signals.hpp"
#include "app/io/dump.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/io/tracked_file.hpp"
#include "app/setup/initial_state.hpp"
#include "app/studies/compare_parts.hpp"
#include "app/util/format.hpp"
#include "physics/model/contact_law.hpp"
#include "render/plot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace trayseg {

namespace fs = std::filesystem;
using namespace compare_detail;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// v rounded down to two significant digits (v > 0), as the double nearest that decimal.
double floor_two_digits(double v) {
  const int e = int(std::floor(std::log10(v))) - 1;
  double mant = std::floor(v / std::pow(10.0, e) + 1e-9);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0fe%d", mant, e);
  double r = std::strtod(buf, nullptr);
  if (r > v) {  // guard against the 1e-9 nudge
    std::snprintf(buf, sizeof buf, "%.0fe%d", mant - 1, e);
    r = std::strtod(buf, nullptr);
  }
  return r;
}

// Everything decided before any output exists.
struct Plan {
  fs::path out;
  Scenario s;       // the file with the overrides
  Scenario sr, sb;  // the same for each backend, at its step
  CompareSteps steps;
  std::vector<std::string> ref_warnings;
  DiscState init;
  SimulationOptions so;
  std::unique_ptr<Backend> ref, b2d;
  double init_seconds = 0;  // (s)
};

// The steps of the comparison, on stderr.
void say_steps(const CompareSteps& c) {
  const CompareTimeStep& ts = c.common;
  if (c.same_step) {
    if (ts.capped)
      std::cerr << "note: Box2D's step " << exact_number(ts.box2d_dt) << " s is above the reference's cap "
                << exact_number(ts.cap) << " s (" << kCompareCapFactor << " x the " << ts.stiffest
                << " stability limit " << exact_number(ts.reference_limit) << " s): both run at "
                << exact_number(ts.dt) << " s\n";
    if (ts.dt > kCompareReferenceMaxDt)
      std::cerr << "note: --same-step: the reference runs at " << exact_number(ts.dt) << " s, above its ceiling "
                << exact_number(kCompareReferenceMaxDt)
                << " s (docs/accuracy.md): Box2D is compared with a degraded reference\n";
    return;
  }
  std::cerr << "note: the reference runs at run.dt = " << exact_number(c.reference_dt) << " s, Box2D at "
            << exact_number(c.box2d_dt) << " s (" << (c.box2d_automatic ? "automatic from the density" : "box2d.dt")
            << ")"
            << (c.one_noise_history() ? ": one noise history\n"
                                      : ": two noise histories, so the per-disc position difference is no "
                                        "measure of the dynamics (--same-step for that)\n");
}

// Refuses bad input (exit 2) before any folder exists; 0 when all is well.
int prepare(const CompareOptions& o, Plan& p) {
  p.out = o.out.empty() ? fs::path("runs") / ("compare_" + fs::path(o.scenario).stem().string()) : fs::path(o.out);
  const auto t0 = Clock::now();
  try {
    if (!(o.threshold > 0) || !std::isfinite(o.threshold))
      throw ScenarioError("--threshold " + exact_number(o.threshold) + ": must be a positive number (D_b)");
    if (!(o.overlay_speedup > 0) || !std::isfinite(o.overlay_speedup))
      throw ScenarioError("--overlay-speedup " + exact_number(o.overlay_speedup) + ": must be > 0");
    p.s = load_for_output(o.scenario, o.overrides, p.out, o.force, /*out_given=*/!o.out.empty(),
                          ResourceOptions{1, {"reference", "box2d"}, true, 0});
    p.steps = compare_steps(p.s, o.same_step);
    // Both backends from the same file and overrides, each at its step.
    auto with = [&](const std::string& backend) {
      std::vector<std::string> ov = o.overrides;
      ov.push_back("run.backend=" + backend);
      ov.push_back("run.dt=" + exact_number(p.steps.reference_dt));
      ov.push_back("box2d.dt=" + exact_number(p.steps.box2d_dt));
      std::vector<std::string> w;
      Scenario x = load_scenario(o.scenario, ov, &w);
      if (backend == "reference") p.ref_warnings = w;
      return x;
    };
    p.sr = with("reference");
    p.sb = with("box2d");
    if (p.sr.backend_dt() != p.steps.reference_dt || p.sb.backend_dt() != p.steps.box2d_dt)
      throw std::logic_error("compare: a backend does not run at its planned step");
    for (const auto& w : p.ref_warnings)
      if (w.rfind("run.dt", 0) == 0) std::cerr << "warning: reference: " << w << "\n";
    say_steps(p.steps);
    p.init = build_initial_state(p.s);
    check_initial_state(p.sr, p.init, "reference");
    check_initial_state(p.sb, p.init, "box2d");
    // As `trayseg run`: the run's guard on both, an initial overlap above it refused.
    p.so.guard = guard_limits(p.s.init_max_overlap);
    p.so.stop_on_signal = true;
    for (const Scenario* x : {&p.sr, &p.sb}) {
      std::unique_ptr<Backend> b = make_backend(*x, p.init, 1);
      if (const auto t = check_overlap(p.init, b->model(), b->name(), b->take_diagnostics().max_overlap, p.so.guard))
        refuse_initial_state(*x, p.init, b->name(), *t);
      (x == &p.sr ? p.ref : p.b2d) = std::move(b);
    }
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // a backend refused the initial state
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  p.init_seconds = seconds_since(t0);
  return 0;
}

// The comparison as it runs: the lanes, the outputs, the samples.
class Comparison {
 public:
  Comparison(const CompareOptions& o, Plan& p)
      : o_(o),
        p_(p),
        ref_(std::move(p.ref), p.so),
        b2d_(std::move(p.b2d), p.so),
        timeline_(p.steps.one_noise_history(), p.steps.reference_dt, p.steps.box2d_dt, p.s.duration),
        log_(o.threshold),
        progress_(o.progress) {
    seg_.seed = p.s.seed;  // the same label shuffles for both backends
    samples_ = timeline_.add(p.s.series_interval);
    if (o.video) {
      frames_ = timeline_.add(p.s.video_frame_interval());
      // The overlay shows two trajectories parting: only with one noise history.
      if (p.steps.one_noise_history()) overlay_ = timeline_.add(o.overlay_speedup / p.s.video_fps);
    }
  }
  // scenario.toml, compare.csv (header), the videos. Throws std::runtime_error.
  void open_outputs();
  void run();
  // Closes the outputs, writes compare.json, compare.gp and compare.png, and
  // says how it ended; the exit code.
  int finish();

 private:
  void sample(const Stop& st);
  void frames(const Stop& st);
  bool failed(const Outcome& r, const Outcome& b);
  void end_on(Lane& lane, const Outcome& r);
  void plot(nlohmann::ordered_json& files);
  std::string heading() const;

  const CompareOptions& o_;
  Plan& p_;
  Lane ref_, b2d_;
  Timeline timeline_;
  std::size_t samples_ = 0, frames_ = kNone, overlay_ = kNone;
  static constexpr std::size_t kNone = std::size_t(-1);
  SampleLog log_;
  SegregationOptions seg_;
  TrackedFile csv_;
  std::unique_ptr<CompareVideos> videos_;
  Progress progress_;
  Ending e_;
  Stop at_;  // the last stop both backends passed
  double wall_ = 0, analysis_seconds_ = 0;
  bool plotted_ = false;
  std::string plot_warning_;
};

void Comparison::open_outputs() {
  const fs::path& out = p_.out;
  fs::create_directories(out);
  if (o_.force)  // an earlier comparison's files this one may not write again
    for (const char* f : {"compare.png", "compare.mp4", "compare_overlay.mp4", "failure_state.lammpstrj",
                          "compare.json.tmp"})
      fs::remove(out / f);
  write_text_file(out / "scenario.toml", p_.sr.to_toml());
  csv_.create(out / "compare.csv");
  csv_.write(csv_header());
  videos_ = std::make_unique<CompareVideos>(p_.s, ref_.sim().model(), out, o_.video, overlay_ != kNone);
  for (std::size_t* stream : {&frames_, &overlay_})
    if (*stream != kNone && !(stream == &frames_ ? videos_->video_open() : videos_->overlay_open())) {
      timeline_.drop(*stream);
      *stream = kNone;
    }
}

void Comparison::sample(const Stop& st) {
  const auto a0 = Clock::now();
  const Model& mr = ref_.sim().model();
  Sample x;
  x.t = st.t;
  x.t_ref = double(st.ref) * mr.dt;
  x.t_b2d = double(st.b2d) * b2d_.sim().model().dt;
  const PositionDifference pd = position_difference(ref_.state(), b2d_.state(), mr.Lx);
  x.dr_mean = pd.mean / p_.s.big.diameter;
  x.dr_max = pd.max / p_.s.big.diameter;
  x.ref = observe(ref_.state(), mr, seg_);
  x.b2d = observe(b2d_.state(), b2d_.sim().model(), seg_);
  csv_.write(csv_row(x));
  log_.add(x);
  analysis_seconds_ += seconds_since(a0);
}

void Comparison::frames(const Stop& st) {
  const Model& mr = ref_.sim().model();
  if (frames_ != kNone && st.due[frames_]) {
    const bool one = p_.steps.one_noise_history();
    const Model& mb = b2d_.sim().model();
    videos_->pair(st.t, mr, ref_.state(), one ? "REFERENCE" : "REFERENCE dt " + format_number(mr.dt, "%g") + " s", mb,
                  b2d_.state(), one ? "BOX2D" : "BOX2D dt " + format_number(mb.dt, "%g") + " s");
  }
  if (overlay_ != kNone && st.due[overlay_]) {
    videos_->overlay(st.t, mr, ref_.state(), b2d_.state(), position_difference(ref_.state(), b2d_.state(), mr.Lx),
                     p_.s.big.diameter);
    if (std::isfinite(log_.t_decor)) {  // the early phase is over
      timeline_.drop(overlay_);
      overlay_ = kNone;
    }
  }
}

// The comparison ends as a run ends, on the outcome of `lane`.
void Comparison::end_on(Lane& lane, const Outcome& r) {
  const std::string name = lane.sim().backend().name();
  e_.status = r.exit_code();
  if (r.status == Outcome::Status::Interrupted) {
    e_.signal = r.signal;
    return;
  }
  e_.failure = r.message;
  if (r.status == Outcome::Status::Stopped) {
    const GuardTrip& t = *r.trip;
    e_.failure_j = {{"disc", t.disc}, {"dump_id", t.disc + 1}, {"step", r.step}, {"time", r.time},
                    {"backend", name}, {"what", t.what}, {"likely_cause", t.cause}};
    const Model& m = lane.sim().model();
    try {
      write_text_file(p_.out / "failure_state.lammpstrj",
                      dump_frame_text(r.time, r.step, m.Lx, m.Ly, lane.sim().state()));
      e_.failure_j["state"] = "failure_state.lammpstrj";
    } catch (const std::exception& ex) {
      std::cerr << "error: " << ex.what() << "\n";
    }
  } else {
    e_.failure_j = {{"step", r.step}, {"time", r.time}, {"backend", name}, {"what", r.message}};
  }
}

// A guard stop or an error of either backend (the earlier in simulated
// time; the reference on a tie) ends the comparison; else a signal does.
bool Comparison::failed(const Outcome& r, const Outcome& b) {
  auto bad = [](const Outcome& x) {
    return x.status == Outcome::Status::Stopped || x.status == Outcome::Status::Error;
  };
  if (bad(r) && (!bad(b) || r.time <= b.time)) end_on(ref_, r);
  else if (bad(b)) end_on(b2d_, b);
  else if (!r.ok()) end_on(ref_, r);
  else if (!b.ok()) end_on(b2d_, b);
  return e_.status != kExitOk;
}

void Comparison::run() {
  const auto t0 = Clock::now();
  const double n = double(p_.init.size());
  at_ = timeline_.first();
  try {
    if (!failed(ref_.start(), b2d_.start())) {
      sample(at_);
      frames(at_);
    }
    while (e_.status == kExitOk && !timeline_.done()) {
      const Stop st = timeline_.next();
      ref_.go(st.ref);
      b2d_.go(st.b2d);
      const Outcome r = ref_.wait(), b = b2d_.wait();
      if (failed(r, b)) break;
      at_ = st;
      if (st.due[samples_] || st.last) sample(st);
      frames(st);
      progress_.update(st.t, p_.s.duration, seconds_since(t0), double(st.ref + st.b2d) * n);
    }
  } catch (const std::exception& ex) {  // writing an output (both lanes are idle)
    e_.status = kExitFailure;
    e_.failure = "compare stopped on an error at t = " + format_number(at_.t) + " s: " + ex.what();
    e_.failure_j = {{"time", at_.t}, {"what", ex.what()}};
  }
  wall_ = seconds_since(t0);
  progress_.finish(at_.t, p_.s.duration, wall_, double(at_.ref + at_.b2d) * n);
}

std::string Comparison::heading() const {
  const DiscState& d = p_.init;
  return "trayseg compare " + fs::path(o_.scenario).filename().string() + ": " +
         std::to_string(std::count(d.species.begin(), d.species.end(), 0)) + " big + " +
         std::to_string(std::count(d.species.begin(), d.species.end(), 1)) + " small discs, " +
         (p_.steps.one_noise_history()
              ? "dt " + format_number(p_.steps.reference_dt, "%g")
              : "dt reference " + format_number(p_.steps.reference_dt, "%g") + " s, Box2D " +
                    format_number(p_.steps.box2d_dt, "%g")) +
         " s, seed " + std::to_string(p_.s.seed);
}

void Comparison::plot(nlohmann::ordered_json& files) {
  FigureInput f;
  f.heading = heading();
  f.one_noise_history = p_.steps.one_noise_history();
  f.duration = at_.t > 0 ? at_.t : p_.s.duration;
  f.threshold = o_.threshold;
  f.t_decor = log_.t_decor;
  f.kT_noise_ratio = p_.s.small.drag / p_.s.big.drag;
  const std::string script = figure_script(f);
  files["plot_script"] = "compare.gp";
  if (log_.samples.size() < 2) {  // nothing to draw a curve of
    write_text_file(p_.out / "compare.gp", script);
    plot_warning_ = "fewer than two samples";
    return;
  }
  const PlotResult r = gnuplot_figure(p_.out, "compare", script);
  plotted_ = r.ok;
  if (r.ok) files["plot"] = "compare.png";
  else plot_warning_ = r.message;
}

int Comparison::finish() {
  csv_.close();
  nlohmann::ordered_json files = {{"csv", "compare.csv"}, {"scenario", "scenario.toml"}};
  const nlohmann::ordered_json videos = videos_->close(o_.overlay_speedup);
  for (const auto& [k, v] : videos.items()) files[k] = v;
  plot(files);
  ReportInput in;
  in.options = &o_;
  in.scenario = &p_.s;
  in.steps = &p_.steps;
  in.reference_warnings = &p_.ref_warnings;
  in.init = &p_.init;
  in.log = &log_;
  in.ending = &e_;
  in.ref = &ref_.sim();
  in.b2d = &b2d_.sim();
  in.reference_skin = p_.sr.skin;
  in.box2d = p_.sb.box2d;
  in.simulated_time = at_.t;
  in.sample_interval = timeline_.interval(samples_);
  in.wall = wall_;
  in.init_wall = p_.init_seconds;
  in.render_wall = videos_->render_seconds();
  in.analysis_wall = analysis_seconds_;
  in.outputs = files;
  int status = e_.status;
  try {
    write_json_atomically(p_.out / "compare.json", compare_report(in));
  } catch (const std::exception& ex) {
    std::cerr << "error: " << ex.what() << "\n";
    if (status == kExitOk) status = kExitFailure;
  }
  if (!plot_warning_.empty()) std::cerr << "warning: no compare.png: " << plot_warning_ << "\n";
  if (!e_.failure.empty()) std::cerr << "error: " << e_.failure << "\n";
  if (e_.signal != 0)
    std::cerr << "interrupted by " << signal_name(e_.signal) << " at t = " << format_number(at_.t)
              << " s; compare does not resume: run it again\n";
  if (p_.steps.one_noise_history())
    std::cerr << "decorrelation (mean |dr| > " << exact_number(o_.threshold) << " D_b): "
              << (std::isfinite(log_.t_decor) ? exact_number(log_.t_decor) + " s" : std::string("not reached"))
              << "\n";
  std::cerr << (e_.status == kExitOk ? "wrote " : "partial outputs (status \"" + std::string(e_.signal ? "interrupted" : "failed") + "\" in compare.json): ")
            << p_.out.string() << "/{compare.csv,compare.json,compare.gp" << (plotted_ ? ",compare.png" : "")
            << ",scenario.toml" << (files.contains("video") ? ",compare.mp4" : "")
            << (files.contains("overlay_video") ? ",compare_overlay.mp4" : "")
            << (e_.failure_j.contains("state") ? ",failure_state.lammpstrj" : "") << "}\n";
  return status;
}

}  // namespace

CompareTimeStep compare_time_step(const Scenario& s) {
  CompareTimeStep c;
  Scenario b = s;
  b.backend = "box2d";
  c.box2d_dt = b.backend_dt();
  const ContactLimits cl = contact_limits(s.model());
  c.reference_limit = cl.stability_limit;
  c.stiffest = cl.stiffest;
  c.cap = floor_two_digits(kCompareCapFactor * c.reference_limit);
  c.capped = c.box2d_dt > c.cap;
  c.dt = c.capped ? c.cap : c.box2d_dt;
  return c;
}

CompareSteps compare_steps(const Scenario& s, bool same_step) {
  CompareSteps c;
  c.common = compare_time_step(s);
  c.same_step = same_step;
  c.box2d_automatic = !(s.box2d_dt > 0);
  if (same_step) {
    c.reference_dt = c.box2d_dt = c.common.dt;
    return c;
  }
  if (s.dt > kCompareReferenceMaxDt)
    throw ScenarioError(s.where() + ": key 'run.dt' = " + exact_number(s.dt) + ": compare runs the reference at run.dt, " +
                        "which must be at most " + exact_number(kCompareReferenceMaxDt) +
                        " s, the full accuracy report's step, every observable within tolerance "
                        "(docs/accuracy.md); set run.dt = " +
                        exact_number(kCompareReferenceMaxDt) +
                        " or less, or pass --same-step to run both backends at one step (" +
                        exact_number(c.common.dt) + " s here)");
  c.reference_dt = s.dt;
  c.box2d_dt = c.common.box2d_dt;
  return c;
}

int compare_command(const CompareOptions& o) {
  Plan p;
  if (const int rc = prepare(o, p)) return rc;
  SignalScope signals;
  try {
    Comparison c(o, p);
    try {
      c.open_outputs();
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return kExitFailure;
    }
    c.run();
    return c.finish();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace trayseg
