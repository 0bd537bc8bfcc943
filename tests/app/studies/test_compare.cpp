// `trayseg compare`: the steps of both modes; a short --same-step run writes
// every output with the expected columns and rows; at t = 0 both backends
// hold the shared initial state; the per-disc difference grows and stays
// finite; the videos are H.264; the default mode runs each backend at its
// own step and samples both at common times; a blow-up of either backend
// ends compare as it ends `trayseg run`; without gnuplot there is no PNG;
// bad input is refused (exit 2) before any folder exists.
#include "physics/analysis/analysis.hpp"
#include "physics/box2d/box2d_backend.hpp"
#include "app/studies/compare.hpp"
#include "tests/helpers.hpp"
#include "app/setup/initial_state.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

// The stripes scenario on a 10 x 10 cm tray (38 big + 86 small discs), 0.5 s,
// a sample every 0.05 s and a video frame every 0.04 s.
const std::vector<std::string> kSmall = {"tray.Lx=10", "tray.Ly=10", "run.duration=0.5",
                                         "run.series_interval=0.05", "video.speedup=1",
                                         "video.whole_periods=false"};  // a frame every 0.04 s

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  c.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> r;
    for (const auto& f : split(line)) r.push_back(std::strtod(f.c_str(), nullptr));
    c.rows.push_back(r);
  }
  return c;
}

// Box2D keeps positions relative to the tray centre (x - Lx/2, y - Ly/2) and
// adds the half-lengths back in read_state: at t = 0 it reports exactly these.
DiscState centred_round_trip(const DiscState& d, double Lx, double Ly) {
  DiscState r = d;
  const double hx = 0.5 * Lx, hy = 0.5 * Ly;
  for (std::size_t i = 0; i < d.size(); ++i) {
    r.x[i] = (d.x[i] - hx) + hx;
    r.y[i] = (d.y[i] - hy) + hy;
  }
  return r;
}

TEST(Compare, TimeStepIsBox2DsCappedByTheReference) {
  const Scenario s = load_scenario(kStripes, {});
  const CompareTimeStep t = compare_time_step(s);
  EXPECT_EQ(t.box2d_dt, 1e-3);  // automatic: total area fraction 0.64 <= 0.70
  EXPECT_NEAR(t.reference_limit, 5.1029e-4, 1e-7);
  EXPECT_EQ(t.stiffest, "small-small");
  EXPECT_EQ(t.cap, 2.5e-4);  // 0.5 x 5.1029e-4 = 2.551e-4, two digits, rounded down
  EXPECT_TRUE(t.capped);
  EXPECT_EQ(t.dt, 2.5e-4);
  const CompareTimeStep u = compare_time_step(load_scenario(kStripes, {"box2d.dt=1e-4"}));
  EXPECT_FALSE(u.capped);
  EXPECT_EQ(u.dt, 1e-4);
}

TEST(Compare, OwnStepsAreRunDtAndBox2DsStep) {
  const Scenario s = load_scenario(kStripes, {});
  const CompareSteps c = compare_steps(s, false);
  EXPECT_FALSE(c.same_step);
  EXPECT_EQ(c.reference_dt, 6e-6);  // the scenario's run.dt
  EXPECT_EQ(c.box2d_dt, 1e-3);      // Box2D's automatic step
  EXPECT_TRUE(c.box2d_automatic);
  EXPECT_FALSE(c.one_noise_history());
  // At the ceiling (kCompareReferenceMaxDt), and Box2D's own step when set.
  const CompareSteps d = compare_steps(load_scenario(kStripes, {"run.dt=2.5e-5", "box2d.dt=5e-4"}), false);
  EXPECT_EQ(d.reference_dt, kCompareReferenceMaxDt);
  EXPECT_EQ(d.box2d_dt, 5e-4);
  EXPECT_FALSE(d.box2d_automatic);
  // Equal steps: one noise history even in this mode.
  EXPECT_TRUE(compare_steps(load_scenario(kStripes, {"run.dt=2.5e-5", "box2d.dt=2.5e-5"}), false).one_noise_history());
  // Above the ceiling: refused.
  EXPECT_THROW(compare_steps(load_scenario(kStripes, {"run.dt=2.6e-5"}), false), ScenarioError);
  EXPECT_THROW(compare_steps(load_scenario(kStripes, {"run.dt=2.5e-4"}), false), ScenarioError);
  // --same-step: both at the common step, whatever run.dt is.
  const CompareSteps e = compare_steps(load_scenario(kStripes, {"run.dt=2.5e-4"}), true);
  EXPECT_TRUE(e.same_step);
  EXPECT_EQ(e.reference_dt, 2.5e-4);
  EXPECT_EQ(e.box2d_dt, 2.5e-4);
  EXPECT_TRUE(e.one_noise_history());
}

TEST(Compare, BothBackendsStartFromTheSharedInitialState) {
  Scenario s = load_scenario(kStripes, {"tray.Lx=10", "tray.Ly=10"});
  const DiscState init = build_initial_state(s);
  s.dt = s.box2d_dt = compare_time_step(s).dt;
  Scenario sr = s, sb = s;
  sr.backend = "reference";
  sb.backend = "box2d";
  const auto r = make_backend(sr, init, 1);
  const auto b = make_backend(sb, init, 1);
  DiscState a, c;
  r->read_state(a);
  b->read_state(c);
  EXPECT_EQ(a.x, init.x);
  EXPECT_EQ(a.y, init.y);
  const DiscState expect = centred_round_trip(init, s.Lx, s.Ly);
  EXPECT_EQ(c.x, expect.x);
  EXPECT_EQ(c.y, expect.y);
  // So the position difference at t = 0 is that rounding only: at most half a
  // unit in the last place of Lx/2 per coordinate (0 for most discs).
  const PositionDifference p = position_difference(a, c, s.Lx);
  const PositionDifference q = position_difference(init, expect, s.Lx);
  EXPECT_EQ(p.mean, q.mean);
  EXPECT_EQ(p.max, q.max);
  const double ulp = std::nextafter(0.5 * s.Lx, 1e300) - 0.5 * s.Lx;
  EXPECT_LE(p.max, std::sqrt(2.0) * ulp);
}

TEST(Compare, SameStepShortRunWritesEveryOutput) {
  const fs::path out = fresh_dir("compare");
  CompareOptions o;
  o.scenario = kStripes;
  o.overrides = kSmall;
  o.out = out.string();
  o.progress = false;
  o.same_step = true;
  ASSERT_EQ(compare_command(o), kExitOk);
  for (const char* f : {"compare.csv", "compare.json", "compare.mp4", "compare_overlay.mp4",
                        "compare.gp", "compare.png", "scenario.toml"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;

  const Csv c = read_csv(out / "compare.csv");
  std::vector<std::string> expect = {"t", "dr_mean_Db", "dr_max_Db"};
  for (const char* b : {"reference", "box2d"})
    for (const char* q : {"kT_big", "kT_small", "kT_ratio", "order", "m_star", "Sx_peak", "Sy_peak"})
      expect.push_back(std::string(q) + "_" + b);
  EXPECT_EQ(c.header, expect);
  ASSERT_EQ(c.rows.size(), 11u);  // t = 0, 0.05, ..., 0.5
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    ASSERT_EQ(c.rows[k].size(), expect.size()) << "row " << k;
    EXPECT_NEAR(c.rows[k][0], 0.05 * double(k), 1e-9);
  }
  const std::size_t mean = c.col("dr_mean_Db"), max = c.col("dr_max_Db");
  // t = 0: the shared initial state, up to Box2D's centred read-back
  // (see BothBackendsStartFromTheSharedInitialState): below 1e-15 D_b.
  EXPECT_EQ(c.rows[0][0], 0.0);
  EXPECT_LE(c.rows[0][mean], 1e-15);
  EXPECT_LE(c.rows[0][max], 1e-15);
  // Then the trajectories part: the difference grows, but stays a finite
  // distance inside the tray (minimum image: at most sqrt((Lx/2)^2 + Ly^2)).
  const double bound = std::hypot(5.0, 10.0);
  for (std::size_t k = 1; k < c.rows.size(); ++k) {
    EXPECT_TRUE(std::isfinite(c.rows[k][mean]) && std::isfinite(c.rows[k][max])) << "row " << k;
    EXPECT_GT(c.rows[k][mean], 1e-6) << "row " << k;
    EXPECT_LE(c.rows[k][mean], c.rows[k][max]);
    EXPECT_LE(c.rows[k][max], bound);
  }
  EXPECT_GT(c.rows.back()[mean], c.rows[1][mean]);
  // Observables: kT finite and positive after t = 0, m* in 1..floor(Lx / 2 D_b).
  for (const char* b : {"reference", "box2d"}) {
    const std::size_t kb = c.col(std::string("kT_big_") + b), ms = c.col(std::string("m_star_") + b);
    const std::size_t od = c.col(std::string("order_") + b);
    EXPECT_EQ(c.rows[0][kb], 0.0);  // discs start at rest
    for (std::size_t k = 1; k < c.rows.size(); ++k) {
      EXPECT_GT(c.rows[k][kb], 0.0);
      EXPECT_TRUE(std::isfinite(c.rows[k][kb]));
      EXPECT_GE(c.rows[k][ms], 1.0);
      EXPECT_LE(c.rows[k][ms], 5.0);
      EXPECT_TRUE(std::isfinite(c.rows[k][od]));
      EXPECT_LT(std::fabs(c.rows[k][od]), 1.0);
    }
  }
  // Both start from one state: the same analysis at t = 0.
  EXPECT_EQ(c.rows[0][c.col("order_reference")], c.rows[0][c.col("order_box2d")]);
  EXPECT_EQ(c.rows[0][c.col("m_star_reference")], c.rows[0][c.col("m_star_box2d")]);

  nlohmann::json j;
  std::ifstream(out / "compare.json") >> j;
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["mode"], "same_step");
  EXPECT_EQ(j["noise_histories"], 1);
  EXPECT_EQ(j["decorrelation"]["meaningful"], true);
  EXPECT_EQ(j["time_step"]["reference_degraded"], true);  // 2.5e-4 s > 2.5e-5 s
  EXPECT_EQ(j["sample_times"]["max_offset_between_backends"], 0.0);
  EXPECT_EQ(j["discs"], 124);
  EXPECT_EQ(j["backends"]["reference"]["steps"], 2000);
  EXPECT_EQ(j["backends"]["box2d"]["steps"], 2000);
  EXPECT_EQ(j["simulated_time"], 0.5);
  EXPECT_EQ(j["time_step"]["dt"], 2.5e-4);
  EXPECT_EQ(j["time_step"]["box2d_dt"], 1e-3);
  EXPECT_EQ(j["time_step"]["capped"], true);
  EXPECT_EQ(j["backends"]["reference"]["model_dt"], 2.5e-4);
  EXPECT_EQ(j["backends"]["box2d"]["model_dt"], 2.5e-4);
  EXPECT_GT(j["backends"]["reference"]["wall_time"].get<double>(), 0.0);
  EXPECT_GT(j["backends"]["box2d"]["wall_time"].get<double>(), 0.0);
  EXPECT_EQ(j["decorrelation"]["threshold_Db"], 0.5);
  const bool reached = j["decorrelation"]["reached"];
  bool above = false;
  for (const auto& r : c.rows) above = above || r[mean] > 0.5;
  EXPECT_EQ(reached, above);
  for (const char* q : {"kT_big", "kT_small", "kT_ratio", "order", "m_star", "Sx_peak"}) {
    const auto& b = j["statistics"][q];
    ASSERT_TRUE(b["reference"].is_number()) << q;
    ASSERT_TRUE(b["box2d"].is_number()) << q;
    EXPECT_NEAR(b["difference"].get<double>(), b["box2d"].get<double>() - b["reference"].get<double>(), 1e-12);
  }
  EXPECT_EQ(j["outputs"]["video"]["codec"], "avc1");
  EXPECT_EQ(j["outputs"]["video"]["frames"], 13);  // t = 0, 0.04, ..., 0.48

  // ffprobe reads both videos as H.264 with the frames written.
  for (const char* f : {"compare.mp4", "compare_overlay.mp4"}) {
    const std::string probe = run_capture(
        "ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=codec_name,nb_read_frames "
        "-of csv=p=0 '" + (out / f).string() + "'");
    EXPECT_EQ(probe.substr(0, 5), "h264,") << f << ": " << probe;
    const int frames = std::atoi(probe.substr(5).c_str());
    const std::string key = std::string(f) == "compare.mp4" ? "video" : "overlay_video";
    EXPECT_EQ(frames, j["outputs"][key]["frames"].get<int>()) << f;
    EXPECT_GT(frames, 1) << f;
  }
  // compare.png is gnuplot's drawing of compare.csv with compare.gp.
  EXPECT_EQ(j["outputs"]["plot"], "compare.png");
  EXPECT_EQ(j["outputs"]["plot_script"], "compare.gp");
  const cv::Mat png = cv::imread((out / "compare.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 1200);
  EXPECT_EQ(png.rows, 1380);
  fs::remove_all(out);
}

// Default mode on the small tray: the reference at run.dt = 6e-6 s, Box2D at
// its automatic 1e-3 s, sampled at t_k = 0.05 k (8333.3 reference steps: each
// sample within dt/2 of t_k).
TEST(Compare, OwnStepsSampleBothAtCommonTimes) {
  const fs::path out = fresh_dir("compare_own");
  CompareOptions o;
  o.scenario = kStripes;
  o.overrides = kSmall;
  o.out = out.string();
  o.progress = false;
  ASSERT_EQ(compare_command(o), kExitOk);
  for (const char* f : {"compare.csv", "compare.json", "compare.mp4", "compare.gp", "compare.png", "scenario.toml"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "compare_overlay.mp4"));  // two noise histories: no overlay
  const Csv c = read_csv(out / "compare.csv");
  ASSERT_EQ(c.rows.size(), 11u);
  for (std::size_t k = 0; k < c.rows.size(); ++k) EXPECT_NEAR(c.rows[k][0], 0.05 * double(k), 1e-12) << "row " << k;
  EXPECT_LE(c.rows[0][c.col("dr_max_Db")], 1e-15);  // one initial state
  nlohmann::json j;
  std::ifstream(out / "compare.json") >> j;
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["mode"], "own_steps");
  EXPECT_EQ(j["noise_histories"], 2);
  EXPECT_EQ(j["time_step"]["reference_dt"], 6e-6);
  EXPECT_EQ(j["time_step"]["box2d_dt"], 1e-3);
  EXPECT_EQ(j["time_step"]["reference_dt_limit"], 2.5e-5);
  EXPECT_EQ(j["backends"]["reference"]["model_dt"], 6e-6);
  EXPECT_EQ(j["backends"]["box2d"]["model_dt"], 1e-3);
  EXPECT_EQ(j["backends"]["reference"]["steps"], steps_of(0.5, 6e-6));  // 83333
  EXPECT_EQ(j["backends"]["box2d"]["steps"], 500);
  // The reference's samples lie off t_k by up to dt/2 (0.05 / 6e-6 is not whole), Box2D's on it.
  const double off_r = j["sample_times"]["max_offset_reference"], off_b = j["sample_times"]["max_offset_box2d"];
  EXPECT_GT(off_r, 0.0);
  EXPECT_LE(off_r, 0.5 * 6e-6);
  EXPECT_LE(off_b, 1e-15);
  EXPECT_EQ(j["sample_interval"], 0.05);
  // No decorrelation time: it means nothing with two noise histories.
  EXPECT_EQ(j["decorrelation"]["meaningful"], false);
  EXPECT_FALSE(j["decorrelation"].contains("time"));
  EXPECT_FALSE(j["decorrelation"].contains("threshold_Db"));
  EXPECT_EQ(j["statistics"]["window"]["from"], 0.25);  // the second half
  EXPECT_EQ(j["statistics"]["window"]["samples"], 6);
  EXPECT_FALSE(j["outputs"].contains("overlay_video"));
  // scenario.toml holds both steps: `trayseg run` of it runs the reference as compare did.
  const Scenario back = load_scenario((out / "scenario.toml").string(), {});
  EXPECT_EQ(back.dt, 6e-6);
  EXPECT_EQ(back.box2d_dt, 1e-3);
  EXPECT_EQ(back.backend, "reference");
  fs::remove_all(out);
}

// The "error: " lines of a command's stderr and its exit code.
struct Ended {
  int rc = -1;
  std::vector<std::string> errors;
};

Ended run_ended(const std::string& args) {
  const std::string log = run_capture(std::string(TRAYSEG_BINARY) + " " + args + " 2>&1; echo rc=$?");
  Ended e;
  std::stringstream ss(log);
  for (std::string line; std::getline(ss, line);) {
    if (line.rfind("error: ", 0) == 0) e.errors.push_back(line);
    if (line.rfind("rc=", 0) == 0) e.rc = std::atoi(line.c_str() + 3);
  }
  return e;
}

nlohmann::json read_json(const fs::path& p) {
  nlohmann::json j;
  std::ifstream(p) >> j;
  return j;
}

// A blow-up found by the guard in compare and in `trayseg run` of compare's
// scenario.toml with the same backend (same dt, seed, initial state, and
// sample steps that are whole numbers of the guard's grid, so both check
// the same steps): the same exit code, disc, step and backend, and the same
// message. Cases: the reference with soft contacts (contact.kn = 500 g/s^2
// lets the driven discs overlap by more than 0.5 D at t = 0.2 s), and Box2D
// at box2d.dt = 4e-3 s (the coarsest step that resolves the drive) under a
// 5 cm drive (stopped at t = 0.15 s). Samples every 0.04 s: 1600 steps of
// the reference, 10 of Box2D.
TEST(Compare, BlowUpEndsCompareAsItEndsRun) {
  const std::string common = " --set tray.Lx=10 --set tray.Ly=10 --set run.duration=1 --set run.dt=2.5e-5"
                             " --set run.series_interval=0.04 --no-video --no-progress";
  for (const auto& [backend, setting] :
       {std::pair<std::string, std::string>{"reference", "contact.kn=500"},
        std::pair<std::string, std::string>{"box2d", "box2d.dt=4e-3 --set tray.amplitude=5"}}) {
    SCOPED_TRACE(backend);
    const fs::path out = fresh_dir("compare_blowup_" + backend), run = fresh_dir("compare_blowup_run_" + backend);
    const Ended c = run_ended("compare '" + kStripes + "' --set " + setting + common + " --out '" + out.string() + "'");
    EXPECT_EQ(c.rc, 1);
    ASSERT_EQ(c.errors.size(), 1u);
    const nlohmann::json j = read_json(out / "compare.json");
    EXPECT_EQ(j["status"], "failed");
    EXPECT_EQ("error: " + j["failure"].get<std::string>(), c.errors[0]);
    const nlohmann::json& f = j["failure_details"];
    EXPECT_EQ(f["backend"], backend);
    EXPECT_TRUE(fs::is_regular_file(out / "failure_state.lammpstrj"));
    // The outputs written so far are closed and whole: the CSV ends at the
    // last sample before the stop, and the JSON says so.
    const Csv csv = read_csv(out / "compare.csv");
    ASSERT_GE(csv.rows.size(), 2u);
    EXPECT_LT(csv.rows.back()[0], f["time"].get<double>());
    EXPECT_NEAR(j["simulated_time"].get<double>(), csv.rows.back()[0], 1e-12);

    const Ended r = run_ended("run '" + (out / "scenario.toml").string() + "' --set run.backend=" + backend +
                              " --set run.dump_interval=0.05 --no-video --no-progress --out '" + run.string() + "'");
    EXPECT_EQ(r.rc, c.rc);
    ASSERT_FALSE(r.errors.empty());
    EXPECT_EQ(r.errors[0], c.errors[0]);
    const nlohmann::json s = read_json(run / "summary.json");
    EXPECT_EQ(s["status"], "failed");
    for (const char* k : {"disc", "step", "time", "backend", "what"}) EXPECT_EQ(s["failure_details"][k], f[k]) << k;
    fs::remove_all(out);
    fs::remove_all(run);
  }
}

// --same-step: the reference at Box2D's step (1e-3 s: with soft contacts the
// cap is far above it) meets a blow-up too (contact.kn = 300 g/s^2: at t =
// 0.25 s), as `trayseg run` does at that dt.
TEST(Compare, SameStepBlowUpEndsAsRun) {
  const fs::path out = fresh_dir("compare_same_blowup"), run = fresh_dir("compare_same_blowup_run");
  CompareOptions o;
  o.scenario = kStripes;
  o.overrides = {"tray.Lx=10", "tray.Ly=10", "run.duration=1", "run.series_interval=0.05", "contact.kn=300"};
  o.out = out.string();
  o.progress = false;
  o.video = false;
  o.same_step = true;
  EXPECT_EQ(compare_command(o), kExitFailure);
  const nlohmann::json j = read_json(out / "compare.json");
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["time_step"]["dt"], 1e-3);
  RunOptions ro;
  ro.scenario = (out / "scenario.toml").string();
  ro.overrides = {"run.dump_interval=0.05"};
  ro.out = run.string();
  ro.progress = false;
  ro.video = false;
  ro.threads = 1;
  EXPECT_EQ(run_command(ro), kExitFailure);
  const nlohmann::json s = read_json(run / "summary.json");
  EXPECT_EQ(s["failure"], j["failure"]);
  EXPECT_EQ(s["failure_details"]["step"], j["failure_details"]["step"]);
  EXPECT_EQ(j["failure_details"]["backend"], "reference");
  fs::remove_all(out);
  fs::remove_all(run);
}

// Without gnuplot on the PATH: compare.gp, no compare.png, exit 0.
TEST(Compare, WithoutGnuplotNoPng) {
  const fs::path out = fresh_dir("compare_nognuplot");
  const std::string set = " --set tray.Lx=10 --set tray.Ly=10 --set run.duration=0.2 --set run.dt=2.5e-5"
                          " --set run.series_interval=0.05 --no-video --no-progress";
  const int rc = std::system(("PATH=/nonexistent " + std::string(TRAYSEG_BINARY) + " compare '" + kStripes + "'" + set +
                              " --out '" + out.string() + "' 2>/dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  EXPECT_TRUE(fs::is_regular_file(out / "compare.gp"));
  EXPECT_FALSE(fs::exists(out / "compare.png"));
  const nlohmann::json j = read_json(out / "compare.json");
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["outputs"]["plot_script"], "compare.gp");
  EXPECT_FALSE(j["outputs"].contains("plot"));
  // With gnuplot the script alone redraws it.
  ASSERT_EQ(std::system(("cd '" + out.string() + "' && gnuplot compare.gp 2>/dev/null").c_str()), 0);
  EXPECT_EQ(cv::imread((out / "compare.png").string()).cols, 1200);
  fs::remove_all(out);
}

TEST(Compare, RefusesANonEmptyFolderWithoutForce) {
  const fs::path out = fresh_dir("compare_busy");
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "mine\n";
  CompareOptions o;
  o.scenario = kStripes;
  o.overrides = kSmall;
  o.out = out.string();
  o.progress = false;
  o.video = false;
  EXPECT_EQ(compare_command(o), kExitBadInput);
  EXPECT_FALSE(fs::exists(out / "compare.csv"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
  fs::remove_all(out);
}

TEST(Compare, BadInputMakesNoFolder) {
  const fs::path out = fresh_dir("compare_bad");
  CompareOptions o;
  o.scenario = kStripes;
  o.out = out.string();
  o.progress = false;
  o.overrides = {"tray.Lx=-1"};
  EXPECT_EQ(compare_command(o), kExitBadInput);
  o.overrides = {"no.such_key=1"};
  EXPECT_EQ(compare_command(o), kExitBadInput);
  o.overrides = kSmall;
  o.threshold = 0;
  EXPECT_EQ(compare_command(o), kExitBadInput);
  o.threshold = 0.5;
  o.overrides = {"run.dt=1e-4"};  // above the reference ceiling
  EXPECT_EQ(compare_command(o), kExitBadInput);
  o.overrides = kSmall;
  o.threshold = 0.5;
  o.scenario = kStripes + ".missing";
  EXPECT_EQ(compare_command(o), kExitBadInput);
  EXPECT_FALSE(fs::exists(out));
  // The command line: the same refusals, exit 2.
  const std::string dir = " --out '" + out.string() + "'";
  EXPECT_EQ(run_trayseg("compare '" + kStripes + "' --set tray.Ly=0" + dir), 2);
  EXPECT_EQ(run_trayseg("compare '" + kStripes + "' --threshold -1" + dir), 2);
  EXPECT_EQ(run_trayseg("compare '" + kStripes + "' --set run.dt=1e-4" + dir), 2);
  EXPECT_EQ(run_trayseg("compare" + dir), 2);
  EXPECT_FALSE(fs::exists(out));
  // An init.file that the run's guard refuses (a speed of 1e300 cm/s) is
  // refused here too, before either backend is built (Box2D asserted on it).
  const fs::path in = fresh_dir("compare_hostile");
  fs::create_directories(in);
  std::ofstream(in / "d.lammpstrj") << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n"
                                       "0 40\n0 20\n-0.5 0.5\nITEM: ATOMS id type radius x y vx vy\n"
                                       "1 1 0.5 10 10 1e300 0\n2 2 0.35 20 5 0 0\n";
  std::ofstream(in / "s.toml") << "[run]\nduration = 0.1\n[init]\nkind = \"file\"\nfile = '" << (in / "d.lammpstrj").string()
                               << "'\n";
  o = CompareOptions{};
  o.scenario = (in / "s.toml").string();
  o.out = out.string();
  o.progress = false;
  EXPECT_EQ(compare_command(o), kExitBadInput);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(in);
}

}  // namespace
}  // namespace trayseg::test
