// `trayseg accuracy` (issue 6): the error measures on cases with known
// answers, the Pareto front, the recommendation rule, and a smoke run of the
// command on a tiny ladder.
#include "app/studies/accuracy.hpp"
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "app/util/format.hpp"
#include "tests/helpers.hpp"
#include "physics/model/contact_law.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace trayseg::test {
namespace {

using namespace trayseg::accuracy;

Setting ref(double dt) { return {"reference", dt, 0, 0}; }

// The law gives e = 0.8 exactly; at dt = 1.5e-6 the measured e is within
// 0.002 of it for every pair type and the wall at 0.1..200 cm/s, and t_c
// within 0.5% of the law.
TEST(AccuracyDeterministic, RestitutionAtFineStepIsTheLaw) {
  const Model m = paper_model(1.5e-6, false, false);
  for (const auto& c : collision_cases()) {
    if (c.speed != 0.1 && c.speed != 200.0) continue;  // the extremes of the range
    const Collision r = measure_collision(ref(1.5e-6), c);
    const double tc = (c.b < 0 ? m.wall(c.a) : m.pair(c.a, c.b)).contact_time;
    std::printf("measured: %s dt 1.5e-6: e = %.5f, t_c = %.5f ms (law %.5f)\n", c.name().c_str(), r.e, r.tc * 1e3, tc * 1e3);
    EXPECT_NEAR(r.e, 0.8, 0.002) << c.name();
    EXPECT_NEAR(r.tc, tc, 0.005 * tc) << c.name();
  }
}

// Box2D's impulse solver has no contact duration: the contact time error
// against the reference is near 100%, while its restitution is exact.
TEST(AccuracyDeterministic, Box2DRestitutionExactContactTimeNot) {
  const Setting b{"box2d", 1e-3, 8, 1};
  const CollisionCase c{0, 0, 10.0};
  const Collision r = measure_collision(b, c), q = measure_collision(ref(3e-6), c);
  std::printf("measured: box2d dt 1e-3 big-big@10: e = %.6f, t_c = %.4g ms; reference t_c = %.4f ms\n", r.e, r.tc * 1e3,
              q.tc * 1e3);
  EXPECT_NEAR(r.e, 0.8, 1e-4);
  ASSERT_TRUE(std::isfinite(r.tc));
  EXPECT_LT(r.tc, 0.5 * q.tc);
}

// The free-disc fit reproduces eq. (5). The reference integrates a free disc
// exactly (OU step and drift), so its phase error is rounding at any dt;
// Box2D's symplectic-Euler position leads by w dt / 2 (box2d_backend.hpp):
// its phase error shrinks with dt, halving with each halving.
TEST(AccuracyDeterministic, FreeDiscPhaseErrorShrinksWithDt) {
  const FreeDisc fine = measure_free_disc(ref(1.5e-6), 1);
  const Model m = paper_model(1.5e-6, true, false);
  const FreeResponse u = free_response(m.drive, m.species[1].mass / m.species[1].drag);
  EXPECT_NEAR(fine.v_amp, u.velocity_amplitude, 1e-6 * u.velocity_amplitude);
  EXPECT_NEAR(fine.v_lag, u.lag, 1e-6);
  EXPECT_NEAR(fine.x_amp, u.velocity_amplitude / u.omega, 1e-4 * u.velocity_amplitude / u.omega);
  const FreeDisc coarse = measure_free_disc(ref(4e-4), 1);
  const double ref_err = std::fabs(std::remainder(coarse.x_lag - fine.x_lag, 2 * kPi));
  std::printf("measured: reference small free disc dt 4e-4: displacement phase error %.3e rad\n", ref_err);
  EXPECT_LT(ref_err, 1e-9);
  double prev = INFINITY;
  for (double dt : {4e-3, 2e-3, 1e-3, 5e-4}) {
    const FreeDisc b = measure_free_disc({"box2d", dt, 8, 1}, 1);
    const double lead = std::remainder(fine.x_lag - b.x_lag, 2 * kPi);
    std::printf("measured: box2d small free disc dt %g: displacement phase lead %.4e rad (w dt/2 = %.4e)\n", dt, lead,
                u.omega * dt / 2);
    EXPECT_NEAR(lead, u.omega * dt / 2, 0.05 * u.omega * dt / 2) << dt;
    EXPECT_LT(std::fabs(lead), 0.6 * prev) << dt;
    prev = std::fabs(lead);
  }
}

TEST(AccuracyDeterministic, FitSinusoidRecoversAmplitudeAndLag) {
  std::vector<double> t, y;
  const double w = 2 * kPi * 12;
  for (int k = 0; k < 300; ++k) {
    t.push_back(0.001 * k);
    y.push_back(3.0 + 0.25 * std::sin(w * t.back() - 1.2));
  }
  const Sinusoid s = accuracy::fit_sinusoid(t, y, w);
  EXPECT_NEAR(s.amplitude, 0.25, 1e-12);
  EXPECT_NEAR(s.lag, 1.2, 1e-12);
}

// Momentum is conserved and e = 0.8 at the striker-chain contact, so the
// three-disc chain's final velocities sum to the striker's (equal masses);
// the reference and Box2D differ (soft vs rigid chain: the known difference).
TEST(AccuracyDeterministic, ChainConservesMomentumAndBackendsDiffer) {
  for (const auto& c : chain_cases()) {
    const auto r = measure_chain(ref(3e-6), c);
    const auto b = measure_chain({"box2d", 1e-3, 8, 1}, c);
    std::printf("measured: %s reference (%.4f, %.4f, %.4f), box2d (%.4f, %.4f, %.4f) v_impact\n", c.name().c_str(), r[0],
                r[1], r[2], b[0], b[1], b[2]);
    EXPECT_NEAR(r[0] + r[1] + r[2], 1.0, 1e-9);
    EXPECT_NEAR(b[0] + b[1] + b[2], 1.0, 1e-5);
    EXPECT_LT(r[0], r[1]);  // ordered after the collisions: no disc overtakes
    EXPECT_LT(r[1], r[2]);
    EXPECT_GT(std::fabs(b[2] - r[2]), 0.1);
  }
}

// make_row: identical measurements give zero error; a known change of one
// quantity gives its relative error in the right column only.
TEST(AccuracyErrors, MakeRowIsRelativeToTheReference) {
  Measurement a;
  a.setting = ref(1.5e-6);
  a.det.free[0] = {0.336, 1.56, 0.00446, 3.13};
  a.det.free[1] = {13.45, 1.42, 0.178, 2.99};
  a.det.collisions = {{0.8, 4.98e-3}, {0.8, 1.2e-3}};
  a.det.chains = {{-0.1, 0.2, 0.9}};
  Statistical st;
  st.runs = 4;
  st.kT = {0.9, 1.3};
  st.kT_se = {0.01, 0.02};
  st.pressure = 2.0;
  st.pressure_se = 0.1;
  st.r = {1, 2};
  st.g = {2.0, 1.0};
  st.g_se = {0.0, 0.0};
  a.stat = st;
  SegregationEnsemble sg;
  sg.runs = 8;
  sg.order = 0.85;
  sg.order_se = 0.005;
  sg.m_star = 4.5;
  sg.m_star_se = 0.2;
  a.seg = sg;
  const AccuracyRow same = make_row(a, a, &a);
  for (int o = 0; o < kObservableCount; ++o) EXPECT_EQ(same.error[std::size_t(o)], 0.0) << observable_name(o);

  Measurement b = a;
  b.setting = ref(6e-6);
  b.det.collisions[1].e = 0.792;  // 1% low
  b.det.free[1].x_lag += 0.01;
  b.det.chains[0][2] = 0.85;
  b.stat->kT[1] = 1.339;          // 3% high
  b.stat->g = {2.0, 1.2};
  const AccuracyRow r = make_row(b, a);
  EXPECT_NEAR(r.error[kRestitution], 0.01, 1e-12);
  EXPECT_NEAR(r.error[kFreePhase], 0.01, 1e-12);
  EXPECT_EQ(r.error[kFreeAmplitude], 0.0);
  EXPECT_EQ(r.error[kContactTime], 0.0);
  EXPECT_NEAR(r.error[kChain], 0.05, 1e-12);
  EXPECT_NEAR(r.error[kKTSmall], 0.03, 1e-12);
  EXPECT_NEAR(r.error_bar[kKTSmall], std::sqrt(2.0) * 0.02 / 1.3, 1e-12);
  EXPECT_EQ(r.error[kKTBig], 0.0);
  EXPECT_NEAR(r.error[kGrDistance], 0.2 / std::sqrt(5.0), 1e-12);

  // Segregation: against the segregation baseline given, not against `ref`.
  EXPECT_TRUE(std::isnan(r.error[kSegregationOrder]));  // no baseline given
  Measurement base = a;
  base.seg->order = 0.80;
  base.seg->m_star = 5.0;
  base.seg->m_star_se = 0.0;
  const AccuracyRow rs = make_row(b, a, &base);
  EXPECT_NEAR(rs.error[kSegregationOrder], 0.05, 1e-12);
  EXPECT_NEAR(rs.error_bar[kSegregationOrder], std::sqrt(2.0) * 0.005, 1e-12);
  EXPECT_NEAR(rs.error[kStripeCount], 0.5, 1e-12);
  EXPECT_NEAR(rs.error_bar[kStripeCount], 0.2, 1e-12);
  EXPECT_NEAR(rs.error[kRestitution], 0.01, 1e-12);  // the rest still against `ref`
  b.seg->failed = 1;  // a run that blew up fails both observables
  EXPECT_TRUE(std::isinf(make_row(b, a, &base).error[kStripeCount]));
  b.seg.reset();
  EXPECT_TRUE(std::isnan(make_row(b, a, &base).error[kSegregationOrder]));

  // No statistical part: those errors are NaN, not zero.
  b.stat.reset();
  EXPECT_TRUE(std::isnan(make_row(b, a).error[kKTBig]));
  // An unstable setting has no errors.
  b.cost.stable = false;
  EXPECT_TRUE(std::isnan(make_row(b, a).error[kRestitution]));
}

TEST(AccuracyPareto, HandMadeFront) {
  // (cost, error): A(1, 10) B(2, 5) C(3, 6) D(4, 1) E(2, 5) F(NaN, 0) G(0.5, 20) H(5, 1)
  const std::vector<std::pair<double, double>> p = {{1, 10}, {2, 5}, {3, 6}, {4, 1}, {2, 5}, {NAN, 0}, {0.5, 20}, {5, 1}};
  const std::vector<bool> expect = {true, true, false, true, true, false, true, false};
  EXPECT_EQ(pareto_front(p), expect);
}

TEST(AccuracyPareto, RecommendTheCheapestPassing) {
  auto row = [](double cost, double e_rest, bool stable = true) {
    AccuracyRow r;
    r.setting = {"x", cost, 0, 0};
    r.cost.wall_per_sim_s = cost;
    r.cost.stable = stable;
    r.error.fill(0.0);
    r.error[kRestitution] = e_rest;
    return r;
  };
  const auto tol = default_tolerances();
  std::vector<AccuracyRow> rows = {row(10, 0.001), row(1, 0.02), row(3, 0.005), row(0.5, 0.0, false)};
  Recommendation rec = recommend(rows, "x", tol);
  EXPECT_EQ(rec.row, 2);
  EXPECT_TRUE(rec.failed.empty());
  rows = {row(10, 0.5), row(1, 0.2)};  // nothing passes: cheapest failing the fewest, and what it fails
  rec = recommend(rows, "x", tol);
  EXPECT_EQ(rec.row, 1);
  ASSERT_EQ(rec.failed.size(), 1u);
  EXPECT_EQ(rec.failed[0], kRestitution);
  EXPECT_EQ(recommend(rows, "none", tol).row, -1);

  // Segregation is measured at chosen settings only: a row without it is
  // not failed for that, a row whose segregation is out of tolerance is.
  auto seg_row = [&](double cost, double seg_error) {
    AccuracyRow r = row(cost, 0.001);
    r.error[kSegregationOrder] = r.error[kStripeCount] = seg_error;
    return r;
  };
  rows = {seg_row(10, 0.0), seg_row(2, NAN), seg_row(1, 0.1)};
  rec = recommend(rows, "x", tol);
  EXPECT_EQ(rec.row, 1);
  EXPECT_TRUE(rec.failed.empty());
  rows = {seg_row(10, 0.0), seg_row(1, INFINITY)};  // its segregation runs failed
  EXPECT_EQ(recommend(rows, "x", tol).row, 0);
}

TEST(AccuracySegregation, EnsembleOfRuns) {
  std::vector<SegregationRun> runs(4);
  const double order[] = {0.84, 0.86, 0.85, 0.10};
  const int m[] = {4, 5, 5, 9};
  for (int k = 0; k < 4; ++k) {
    runs[std::size_t(k)].order = order[k];
    runs[std::size_t(k)].m_star = m[k];
    runs[std::size_t(k)].wall_s = 1.0;
  }
  runs[3].ok = false;  // not counted
  const SegregationEnsemble e = segregation_ensemble(runs);
  EXPECT_EQ(e.runs, 3);
  EXPECT_EQ(e.failed, 1);
  EXPECT_NEAR(e.order, 0.85, 1e-12);
  EXPECT_NEAR(e.order_se, 0.01 / std::sqrt(3.0), 1e-12);  // sd 0.01
  EXPECT_NEAR(e.m_star, 14.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.m_star_se, std::sqrt(1.0 / 3.0) / std::sqrt(3.0), 1e-12);  // sd^2 = (4/9 + 1/9 + 1/9) / 2
}

// A run the guard stops is a measured result whose failure is the message
// `trayseg run` prints for the same scenario at the same setting: the
// reference at 0.9 x its stability limit blows up on the stripes scene
// before the first check of the guard (step 100), which both make there
// (run's series and dumps sample later).
TEST(AccuracyStatistical, StoppedRunRecordsTheMessageOfRun) {
  namespace fs = std::filesystem;
  const std::string scen = std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml";
  const Scenario scene = load_scenario(scen, {});
  const std::string dt = format_number(0.9 * contact_limits(scene.model()).stability_limit, "%.6g");
  StatOptions o;
  o.seeds = 1;
  o.duration = 0.2;
  o.equilibrate = 0.1;
  o.sample_interval = 0.05;
  const StatRun r = measure_stat_run({"reference", std::stod(dt), 0, 0}, scene.model(), build_initial_state(scene), o,
                                     guard_limits(scene.init_max_overlap));
  ASSERT_FALSE(r.ok);
  const fs::path out = fresh_dir("accuracy_stopped");
  const std::string log = run_capture(std::string(TRAYSEG_BINARY) + " run " + scen + " --set run.dt=" + dt +
                                      " --set run.duration=0.2 --threads 1 --no-video --no-progress --out " +
                                      out.string() + " 2>&1; echo rc=$?");
  EXPECT_NE(log.find("rc=1"), std::string::npos) << log;
  std::ifstream f(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["failure_details"]["step"], 100);
  EXPECT_EQ(std::string(j["failure"]), r.failure);
  fs::remove_all(out);
}

TEST(AccuracySegregation, ParsesSettings) {
  const Setting r = parse_setting("reference:6e-6");
  EXPECT_EQ(r.backend, "reference");
  EXPECT_EQ(r.dt, 6e-6);
  EXPECT_EQ(r.velocity_iterations, 0);
  const Setting b = parse_setting("box2d:1e-3:8:4");
  EXPECT_EQ(b.label(), "box2d dt=0.001 it=8 sub=4");
  for (const char* bad : {"reference", "reference:", "reference:x", "reference:-1e-6", "reference:6e-6:1",
                          "box2d:1e-3", "box2d:1e-3:8:0", "box2d:1e-3:8.5:1", "lammps:6e-6", "sph:1"})
    EXPECT_THROW(parse_setting(bad), std::invalid_argument) << bad;
}

// The whole command on a tiny ladder: files exist, rows for every setting and
// observable, a recommendation line per backend.
TEST(AccuracyCommand, SmokeOnTinyLadder) {
  namespace fs = std::filesystem;
  const fs::path out = fresh_dir("accuracy_smoke");
  const std::string cmd = std::string(TRAYSEG_BINARY) + " accuracy --scenario " + TRAYSEG_SOURCE_DIR +
                          "/scenarios/stripes.toml --out " + out.string() +
                          " --reference-dt 2.5e-5 5e-5 --box2d-dt 1e-3 --box2d-iterations 8 --box2d-substeps 1"
                          " --lammps-dt 2.5e-5"
                          " --cost-seconds 0.05 --seeds 2 --duration 0.06 --equilibrate 0.02 --sample-interval 0.02"
                          " --no-progress 2>&1; echo rc=$?";
  const std::string log = run_capture(cmd);
  ASSERT_NE(log.find("rc=0"), std::string::npos) << log;
  for (const char* f : {"speed_vs_error.csv", "speed_vs_error.md", "speed_vs_error.gp", "measurements.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const bool gnuplot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  EXPECT_EQ(fs::exists(out / "speed_vs_error.png"), gnuplot) << log;
  std::ifstream csv(out / "speed_vs_error.csv");
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 4 * kObservableCount);  // reference x 2, box2d, lammps (CI installs lmp)
  std::stringstream md;
  md << std::ifstream(out / "speed_vs_error.md").rdbuf();
  EXPECT_NE(md.str().find("- **reference**: reference dt="), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("- **box2d**: box2d dt=0.001 it=8 sub=1"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("- **lammps**: lammps dt=2.5e-05"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("The reference at the same dt:"), std::string::npos) << md.str();
  // A second run into the same folder is refused (exit 2) without --force.
  const std::string again = run_capture(std::string(TRAYSEG_BINARY) + " accuracy --scenario " + TRAYSEG_SOURCE_DIR +
                                        "/scenarios/stripes.toml --out " + out.string() + " --no-progress 2>&1; echo rc=$?");
  EXPECT_NE(again.find("rc=2"), std::string::npos) << again;
  fs::remove_all(out);
}

// The segregation stage measures what `trayseg run` + `trayseg analyze`
// give for the same seed (the definitions of sweep's ensemble.csv), and its
// errors are the differences of the seed means against the first setting.
TEST(AccuracyCommand, SegregationStageMatchesARunAndItsAnalysis) {
  namespace fs = std::filesystem;
  const fs::path out = fresh_dir("accuracy_seg");
  const std::string scenario = std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml";
  const std::string log = run_capture(
      std::string(TRAYSEG_BINARY) + " accuracy --scenario " + scenario + " --out " + (out / "acc").string() +
      " --reference-dt 2.5e-5 5e-5 --box2d-dt 1e-3 --box2d-iterations 8 --box2d-substeps 1 --no-lammps"
      " --no-statistical --cost-seconds 0.05 --segregation reference:2.5e-5 reference:5e-5 --segregation-seeds 2"
      " --segregation-first-seed 3 --segregation-time 0.5 --no-progress 2>&1; echo rc=$?");
  ASSERT_NE(log.find("rc=0"), std::string::npos) << log;
  // segregation.csv: setting, seed, ok, order, m_star, wall_s, failure
  std::map<std::string, std::vector<std::pair<double, int>>> per;  // setting -> (order, m*) by seed
  {
    std::ifstream f(out / "acc" / "segregation.csv");
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      const auto q = line.find('"', 1);
      std::stringstream rest(line.substr(q + 2));
      std::string seed, ok, order, m;
      std::getline(rest, seed, ',');
      std::getline(rest, ok, ',');
      std::getline(rest, order, ',');
      std::getline(rest, m, ',');
      EXPECT_EQ(ok, "1") << line;
      per[line.substr(1, q - 1)].push_back({std::stod(order), std::stoi(m)});
    }
  }
  ASSERT_EQ(per.size(), 2u);
  const auto& a = per["reference dt=2.5e-05"];
  const auto& b = per["reference dt=5e-05"];
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  // Seed 3 at 2.5e-5 s through `trayseg run` and `trayseg analyze` (its last dump frame).
  const std::string run_log = run_capture(
      std::string(TRAYSEG_BINARY) + " run " + scenario + " --out " + (out / "run").string() +
      " --set run.seed=3 --set run.dt=2.5e-5 --set run.duration=0.5 --no-video --no-progress 2>&1 && " +
      TRAYSEG_BINARY + " analyze " + (out / "run").string() + " 2>&1; echo rc=$?");
  ASSERT_NE(run_log.find("rc=0"), std::string::npos) << run_log;
  std::string header, last, line;
  {
    std::ifstream f(out / "run" / "analysis.csv");
    std::getline(f, header);
    while (std::getline(f, line)) last = line;
  }
  auto column = [&](const std::string& name) {
    std::stringstream h(header), v(last);
    std::string hn, vv;
    while (std::getline(h, hn, ',') && std::getline(v, vv, ','))
      if (hn == name) return std::stod(vv);
    ADD_FAILURE() << name << " not in " << header;
    return std::nan("");
  };
  EXPECT_NEAR(column("t"), 0.5, 1e-9);
  EXPECT_NEAR(a[0].first, column("order"), 1e-6);  // the dump rounds positions
  EXPECT_EQ(double(a[0].second), column("m_star"));
  // The errors in speed_vs_error.csv: |mean - mean of the baseline|.
  std::map<std::string, double> err;
  {
    std::ifstream f(out / "acc" / "speed_vs_error.csv");
    std::getline(f, line);
    while (std::getline(f, line)) {
      std::vector<std::string> c;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) c.push_back(cell);
      if (c.size() > 6 && c[1] == "\"reference dt=5e-05\"" && !c[6].empty()) err[c[5]] = std::stod(c[6]);  // observable, error
    }
  }
  const double order_diff = std::fabs((b[0].first + b[1].first) / 2 - (a[0].first + a[1].first) / 2);
  const double m_diff = std::fabs((b[0].second + b[1].second) / 2.0 - (a[0].second + a[1].second) / 2.0);
  ASSERT_TRUE(err.count("segregation_order")) << "no segregation_order row";
  EXPECT_NEAR(err["segregation_order"], order_diff, 1e-7);
  EXPECT_NEAR(err["stripe_count"], m_diff, 1e-9);
  fs::remove_all(out);
}

TEST(AccuracyCommand, RefusesSegregationSettingsItDoesNotSweep) {
  const std::filesystem::path never = fresh_dir("accuracy_never");
  for (const char* spec : {"box2d:1e-3:2:1", "reference:6e-6", "lammps:6e-6", "reference:abc"}) {
    const std::string log = run_capture(std::string(TRAYSEG_BINARY) + " accuracy --scenario " + kStripes + " --out " +
                                        never.string() +
                                        " --reference-dt 2.5e-5 --box2d-dt 1e-3 --box2d-iterations 8 --segregation " +
                                        spec + " --no-progress 2>&1; echo rc=$?");
    EXPECT_NE(log.find(std::string("--segregation ") + spec + ":"), std::string::npos) << log;
    EXPECT_NE(log.find("rc=2"), std::string::npos) << log;
    EXPECT_FALSE(std::filesystem::exists(never));
  }
}

TEST(AccuracyCommand, RefusesDtAboveTheStabilityLimit) {
  const std::filesystem::path never = fresh_dir("accuracy_never");
  const std::string log = run_capture(std::string(TRAYSEG_BINARY) + " accuracy --scenario " + kStripes + " --out " +
                                      never.string() + " --reference-dt 1e-3 --no-progress 2>&1; echo rc=$?");
  EXPECT_NE(log.find("--reference-dt 0.001"), std::string::npos) << log;
  EXPECT_NE(log.find("rc=2"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(never));
}

}  // namespace
}  // namespace trayseg::test
