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

#include <algorithm>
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

// The phase scan: each case at contact_phases(n) plus the two edge phases.
// The contacts start where they are asked to (the measured start phases are
// spread over [0, 1) at spacing 1/n, the two edges 1e-4 of a step from a
// boundary), and the worst case is at least the single-phase case of the
// earlier reports (phase 0: the 0.01 cm gap).
TEST(AccuracyDeterministic, PhaseScanSpreadsTheStartAndFindsTheWorstCase) {
  const int n = 100;
  for (const CollisionCase& c : {CollisionCase{1, 1, 0.1}, CollisionCase{0, 1, 10.0}, CollisionCase{1, -1, 200.0}}) {
    const Setting s = ref(2e-5);
    const PhaseScan p = scan_collision(s, c, n);
    ASSERT_EQ(p.phases, n + 2) << c.name();
    ASSERT_EQ(p.start_phase.size(), std::size_t(n + 2));
    EXPECT_EQ(p.unmeasured, 0);
    std::vector<double> start(p.start_phase.begin(), p.start_phase.begin() + n);
    std::sort(start.begin(), start.end());
    EXPECT_GE(start.front(), 0.0);
    EXPECT_LT(start.back(), 1.0);
    double widest = 1 - start.back() + start.front();  // the gap across 1 -> 0
    for (int k = 1; k < n; ++k) widest = std::max(widest, start[std::size_t(k)] - start[std::size_t(k - 1)]);
    EXPECT_NEAR(widest, 1.0 / n, 1e-6) << c.name();
    EXPECT_NEAR(p.start_phase[std::size_t(n)], 1e-4, 1e-7) << c.name();
    EXPECT_NEAR(p.start_phase[std::size_t(n + 1)], 1 - 1e-4, 1e-7) << c.name();
    const Collision single = measure_collision(s, c);
    const double single_error = std::fabs(single.e / 0.8 - 1);
    std::printf("measured: %s dt 2e-5: phase 0 |e/0.8 - 1| = %.4e, worst over %d phases %.4e (mean %.4e), e in [%.5f, %.5f]\n",
                c.name().c_str(), single_error, p.phases, p.e_worst, p.e_mean, p.e_min, p.e_max);
    EXPECT_GE(p.e_worst, single_error) << c.name();
    EXPECT_GE(single.e, p.e_min);
    EXPECT_LE(single.e, p.e_max);
    EXPECT_LE(p.e_mean, p.e_worst);
  }
}

// At 2e-5 s the small-small contact's e drops by 1% for contacts starting in
// the last ~0.5% of a step (where its end crosses a step): 100 phases of the
// 0.1 cm/s case alone miss that band; the edge phases find it. The scan's
// worst case is that of 2000 phases within 1% (of the error).
TEST(AccuracyDeterministic, PhaseScanFindsANarrowBand) {
  const Setting s = ref(2e-5);
  const CollisionCase c{1, 1, 0.1};
  const PhaseScan p = scan_collision(s, c, 100);
  double dense = 0, uniform = 0;
  for (int k = 0; k < 2000; ++k) dense = std::max(dense, std::fabs(measure_collision(s, c, nullptr, (k + 0.5) / 2000).e / 0.8 - 1));
  for (double ph : contact_phases(100)) uniform = std::max(uniform, std::fabs(measure_collision(s, c, nullptr, ph).e / 0.8 - 1));
  std::printf("measured: small-small@0.1 dt 2e-5: worst |e/0.8 - 1| over 100 phases %.4e, with the edges %.4e, "
              "over 2000 phases %.4e\n", uniform, p.e_worst, dense);
  EXPECT_GT(p.e_worst, 0.01);  // issue 20: "at 2e-5 s the worst case is about 1.1%"
  EXPECT_NEAR(p.e_worst, dense, 0.01 * dense);
  EXPECT_LT(uniform, 0.5 * dense);  // what the edges add: this case's 100 phases miss the band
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
  const Model law = paper_model(1e-6, false, false);
  for (const auto& c : collision_cases())  // the law's e and t_c for every case
    a.det.collisions.push_back({0.8, (c.b < 0 ? law.wall(c.a) : law.pair(c.a, c.b)).contact_time});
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
  sg.order_cg = 0.5;
  sg.order_cg_se = 0.01;
  sg.stripes = 4.0;
  sg.stripes_se = 0.3;
  a.seg = sg;
  const AccuracyRow same = make_row(a, a, &a);
  for (int o = 0; o < kObservableCount; ++o) EXPECT_NEAR(same.error[std::size_t(o)], 0.0, 1e-15) << observable_name(o);
  EXPECT_FALSE(same.phase_scanned);

  Measurement b = a;
  b.setting = ref(6e-6);
  b.det.collisions[1].e = 0.792;  // 1% below the law
  b.det.free[1].x_lag += 0.01;
  b.det.chains[0][2] = 0.85;
  b.stat->kT[1] = 1.339;          // 3% high
  b.stat->g = {2.0, 1.2};
  const AccuracyRow r = make_row(b, a);
  EXPECT_NEAR(r.error[kRestitution], 0.01, 1e-12);
  EXPECT_NEAR(r.restitution_mean, 0.01 / double(collision_cases().size()), 1e-12);
  EXPECT_NEAR(r.error[kFreePhase], 0.01, 1e-12);
  EXPECT_EQ(r.error[kFreeAmplitude], 0.0);
  EXPECT_NEAR(r.error[kContactTime], 0.0, 1e-15);
  // Against the law, not the reference: the reference's own distance from it does not count.
  Measurement off = a;
  for (auto& k : off.det.collisions) k.e = 0.801;
  EXPECT_NEAR(make_row(b, off).error[kRestitution], 0.01, 1e-12);
  // With phase scans, the worst case over them (and the mean of the means).
  Measurement sc = b;
  sc.det.scans.assign(collision_cases().size(), PhaseScan{});
  for (auto& p : sc.det.scans) {
    p.e_worst = 0.004;
    p.e_mean = 0.002;
    p.tc_worst = 0.003;
    p.tc_mean = 0.001;
  }
  sc.det.scans[7].e_worst = 0.011;
  const AccuracyRow rsc = make_row(sc, a);
  EXPECT_TRUE(rsc.phase_scanned);
  EXPECT_EQ(rsc.error[kRestitution], 0.011);  // not the phase-0 0.01 of collisions[1]
  EXPECT_EQ(rsc.error[kContactTime], 0.003);
  EXPECT_NEAR(rsc.restitution_mean, 0.002, 1e-15);
  sc.det.scans[3].tc_worst = NAN;  // a phase the guard stopped: the worst case is unmeasured
  EXPECT_TRUE(std::isnan(make_row(sc, a).error[kContactTime]));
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
  EXPECT_EQ(rs.error[kSegregationOrderCg], 0.0);
  EXPECT_NEAR(rs.error_bar[kSegregationOrderCg], std::sqrt(2.0) * 0.01, 1e-12);
  EXPECT_EQ(rs.error[kStripeCountRs], 0.0);
  Measurement base_cg = base;
  base_cg.seg->order_cg = 0.56;
  base_cg.seg->stripes = 5.0;
  EXPECT_NEAR(make_row(b, a, &base_cg).error[kSegregationOrderCg], 0.06, 1e-12);
  EXPECT_NEAR(make_row(b, a, &base_cg).error[kStripeCountRs], 1.0, 1e-12);
  EXPECT_NEAR(rs.error[kRestitution], 0.01, 1e-12);  // the rest still against `ref`
  b.seg->failed = 1;  // a run that blew up fails all four observables
  for (int o : {kSegregationOrder, kSegregationOrderCg, kStripeCount, kStripeCountRs})
    EXPECT_TRUE(std::isinf(make_row(b, a, &base).error[std::size_t(o)])) << observable_name(o);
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

// A row of a built table: one setting of backend "x" (dt in s; smaller dt
// costs more), its cost, and every error 0 but the ones a test sets.
AccuracyRow built_row(double dt, double cost, bool stable = true) {
  AccuracyRow r;
  r.setting = {"x", dt, 0, 0};
  r.cost.wall_per_sim_s = cost;
  r.cost.stable = stable;
  r.error.fill(0.0);
  for (int o = 0; o < kObservableCount; ++o)
    if (measured_at_chosen_settings(o)) r.error[std::size_t(o)] = NAN;  // segregation: not measured
  return r;
}

TEST(AccuracyPareto, RecommendTheCheapestPassing) {
  auto row = [](double dt, double cost, double e_rest, bool stable = true) {
    AccuracyRow r = built_row(dt, cost, stable);
    r.error[kRestitution] = e_rest;
    return r;
  };
  const auto tol = default_tolerances();
  std::vector<AccuracyRow> rows = {row(1e-6, 10, 0.001), row(1e-4, 1, 0.02), row(2e-5, 3, 0.005),
                                   row(4e-4, 0.5, 0.0, false)};
  Recommendation rec = recommend(rows, "x", tol);
  EXPECT_EQ(rec.row, 2);
  EXPECT_TRUE(rec.failed.empty());
  rows = {row(1e-6, 10, 0.5), row(1e-4, 1, 0.2)};  // nothing passes: cheapest failing the fewest, and what it fails
  rec = recommend(rows, "x", tol);
  EXPECT_EQ(rec.row, 1);
  ASSERT_EQ(rec.failed.size(), 1u);
  EXPECT_EQ(rec.failed[0], kRestitution);
  EXPECT_EQ(recommend(rows, "none", tol).row, -1);

  // Segregation is measured at chosen settings only: a row without it is
  // not failed for that, a row whose segregation is out of tolerance is.
  auto seg_row = [&](double dt, double cost, double seg_error) {
    AccuracyRow r = row(dt, cost, 0.001);
    for (int o : {kSegregationOrder, kSegregationOrderCg, kStripeCount, kStripeCountRs}) r.error[std::size_t(o)] = seg_error;
    return r;
  };
  rows = {seg_row(1e-6, 10, 0.0), seg_row(1e-5, 2, NAN), seg_row(1e-4, 1, 0.1)};
  rec = recommend(rows, "x", tol);
  EXPECT_EQ(rec.row, 1);
  EXPECT_TRUE(rec.failed.empty());
  rows = {seg_row(1e-6, 10, 0.0), seg_row(1e-4, 1, INFINITY)};  // its segregation runs failed
  EXPECT_EQ(recommend(rows, "x", tol).row, 0);
}

// The per-group recommendation on a built ladder: each group's cheapest
// passing dt; the contact group judged with every smaller dt too (its
// worst case over the phases is not monotonic in dt); the segregation group
// only where measured.
TEST(AccuracyPareto, RecommendPerObservableGroup) {
  EXPECT_EQ(group_of(kFreeAmplitude), kContactGroup);
  EXPECT_EQ(group_of(kRestitution), kContactGroup);
  EXPECT_EQ(group_of(kChain), kContactGroup);
  EXPECT_EQ(group_of(kKTBig), kStatisticalGroup);
  EXPECT_EQ(group_of(kGrDistance), kStatisticalGroup);
  for (int o : {kSegregationOrder, kSegregationOrderCg, kStripeCount, kStripeCountRs}) EXPECT_EQ(group_of(o), kSegregationGroup);
  EXPECT_STREQ(group_name(kSegregationGroup), "segregation");

  // dt (s), cost (wall s / sim s); the cost falls as dt grows.
  const double dt[] = {1.5e-6, 6e-6, 1.2e-5, 2e-5, 2.5e-5, 5e-5, 1e-4, 2e-4, 4e-4};
  const double cost[] = {14, 3.6, 1.8, 1.1, 0.9, 0.5, 0.31, 0.26, 0.18};
  std::vector<AccuracyRow> rows;
  for (int k = 0; k < 9; ++k) rows.push_back(built_row(dt[k], cost[k]));
  const double rest[] = {1e-4, 2e-3, 4.6e-3, 0.0108, 0.0097, 0.022, 0.036, 0.087, 0.68};  // 2e-5 fails, 2.5e-5 passes
  const double kT[] = {0, 0.032, 0.01, 0.02, 0.014, 0.009, 0.026, 0.017, 0.17};           // 6e-6 fails on its point estimate
  for (int k = 0; k < 9; ++k) {
    rows[std::size_t(k)].error[kRestitution] = rest[k];
    rows[std::size_t(k)].error[kKTBig] = kT[k];
  }
  // Segregation at 6e-6 (the baseline), 5e-5, 1e-4 and 2e-4 s only.
  const std::pair<int, double> seg[] = {{1, 0.0}, {5, 0.005}, {6, 0.012}, {7, 0.03}};
  for (const auto& [k, err] : seg) {
    rows[std::size_t(k)].error[kSegregationOrder] = err;
    rows[std::size_t(k)].error[kSegregationOrderCg] = 0.0;
    rows[std::size_t(k)].error[kStripeCount] = rows[std::size_t(k)].error[kStripeCountRs] = 0.1;
  }
  const auto tol = default_tolerances();
  // Contact: 2.5e-5 passes on its own, but 2e-5 does not: the cheapest dt
  // below which every dt passes is 1.2e-5.
  EXPECT_EQ(judged_error(rows, 4, kRestitution), 0.0108);
  EXPECT_EQ(judged_error(rows, 4, kKTBig), 0.014);  // statistical: its own
  Recommendation c = recommend(rows, "x", tol, kContactGroup);
  EXPECT_EQ(c.row, 2);
  EXPECT_TRUE(c.failed.empty());
  // Statistical: the cheapest passing point estimate, whatever smaller dt do (2e-4 s).
  Recommendation st = recommend(rows, "x", tol, kStatisticalGroup);
  EXPECT_EQ(st.row, 7);
  EXPECT_TRUE(st.failed.empty());
  // Segregation: among the rows that measured it, 2e-4 fails its order (0.03 > 0.02): 1e-4.
  Recommendation sg = recommend(rows, "x", tol, kSegregationGroup);
  EXPECT_EQ(sg.row, 6);
  EXPECT_TRUE(sg.failed.empty());
  // Everything at once: 1.2e-5 (contact), where segregation was not measured.
  EXPECT_EQ(recommend(rows, "x", tol).row, 2);
  // An unstable row is never recommended, and no segregation anywhere: no segregation recommendation.
  rows[6].cost.stable = false;
  EXPECT_EQ(recommend(rows, "x", tol, kSegregationGroup).row, 5);
  for (auto& r : rows)
    for (int o : {kSegregationOrder, kSegregationOrderCg, kStripeCount, kStripeCountRs}) r.error[std::size_t(o)] = NAN;
  EXPECT_EQ(recommend(rows, "x", tol, kSegregationGroup).row, -1);
  // A group nothing measured (--no-statistical) has no recommendation.
  std::vector<AccuracyRow> no_stat = rows;
  for (auto& r : no_stat)
    for (int o : {kKTBig, kKTSmall, kWallPressure, kGrDistance}) r.error[std::size_t(o)] = NAN;
  EXPECT_EQ(recommend(no_stat, "x", tol, kStatisticalGroup).row, -1);
  EXPECT_EQ(recommend(no_stat, "x", tol).row, 2);
  // Nothing in the contact group passes below 1.5e-6's tolerance: the cheapest failing the fewest.
  for (auto& r : rows) r.error[kChain] = 0.5;
  c = recommend(rows, "x", tol, kContactGroup);
  ASSERT_EQ(c.failed.size(), 1u);
  EXPECT_EQ(c.failed[0], kChain);
  EXPECT_EQ(c.row, 2);
}

TEST(AccuracySegregation, EnsembleOfRuns) {
  std::vector<SegregationRun> runs(4);
  const double order[] = {0.84, 0.86, 0.85, 0.10};
  const int m[] = {4, 5, 5, 9};
  const double cg[] = {0.50, 0.56, 0.53, 0.0};
  const int bands[] = {4, 4, 6, 1};
  for (int k = 0; k < 4; ++k) {
    runs[std::size_t(k)].order = order[k];
    runs[std::size_t(k)].order_cg = cg[k];
    runs[std::size_t(k)].stripes = bands[k];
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
  EXPECT_NEAR(e.m_star_sd, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_NEAR(e.order_cg, 0.53, 1e-12);
  EXPECT_NEAR(e.order_cg_sd, 0.03, 1e-12);
  EXPECT_NEAR(e.stripes, 14.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.stripes_se, std::sqrt(4.0 / 3.0) / std::sqrt(3.0), 1e-12);  // sd^2 = (4/9 + 4/9 + 16/9) / 2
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
                          " --phases 10 --no-progress 2>&1; echo rc=$?";
  const std::string log = run_capture(cmd);
  ASSERT_NE(log.find("rc=0"), std::string::npos) << log;
  for (const char* f : {"speed_vs_error.csv", "speed_vs_error.md", "speed_vs_error.gp", "measurements.csv", "phase_scan.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  {  // phase_scan.csv: a row per in-process setting (reference x 2, box2d) and case, each of 10 + 2 phases
    std::ifstream f(out / "phase_scan.csv");
    std::string l;
    std::getline(f, l);
    EXPECT_EQ(l.rfind("setting,case,phases,unmeasured,", 0), 0u) << l;
    int n = 0;
    while (std::getline(f, l)) {
      ++n;
      EXPECT_NE(l.find(",12,0,"), std::string::npos) << l;
    }
    EXPECT_EQ(n, 3 * int(collision_cases().size()));
  }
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
  // The recommendation: all at once, then per group, per backend.
  for (const char* b : {"reference", "box2d", "lammps"}) {
    const auto at = md.str().find(std::string("- **") + b + "**:\n  - every observable: " + b + " dt=");
    ASSERT_NE(at, std::string::npos) << b << "\n" << md.str();
    const std::string block = md.str().substr(at, md.str().find("\n- ", at + 1) - at);
    EXPECT_NE(block.find("\n  - contact: " + std::string(b) + " dt="), std::string::npos) << block;
    EXPECT_NE(block.find("\n  - statistical: " + std::string(b) + " dt="), std::string::npos) << block;
    EXPECT_NE(block.find("\n  - segregation: not measured"), std::string::npos) << block;
  }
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
      " --no-statistical --cost-seconds 0.05 --phases 2 --segregation reference:2.5e-5 reference:5e-5 --segregation-seeds 2"
      " --segregation-first-seed 3 --segregation-time 0.5 --no-progress 2>&1; echo rc=$?");
  ASSERT_NE(log.find("rc=0"), std::string::npos) << log;
  // segregation.csv: setting, seed, ok, order, m_star, order_cg, stripe_count_rs, wall_s, failure
  std::map<std::string, std::vector<std::pair<double, int>>> per;  // setting -> (order, m*) by seed
  std::map<std::string, std::vector<std::pair<double, int>>> per_rs;  // setting -> (order_cg, stripe count) by seed
  {
    std::ifstream f(out / "acc" / "segregation.csv");
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      const auto q = line.find('"', 1);
      std::stringstream rest(line.substr(q + 2));
      std::string seed, ok, order, m, cg, bands;
      std::getline(rest, seed, ',');
      std::getline(rest, ok, ',');
      std::getline(rest, order, ',');
      std::getline(rest, m, ',');
      std::getline(rest, cg, ',');
      std::getline(rest, bands, ',');
      EXPECT_EQ(ok, "1") << line;
      per[line.substr(1, q - 1)].push_back({std::stod(order), std::stoi(m)});
      per_rs[line.substr(1, q - 1)].push_back({std::stod(cg), std::stoi(bands)});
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
  EXPECT_NEAR(per_rs["reference dt=2.5e-05"][0].first, column("order_cg"), 1e-6);
  EXPECT_EQ(double(per_rs["reference dt=2.5e-05"][0].second), column("stripe_count_rs"));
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
  const auto &ca = per_rs["reference dt=2.5e-05"], &cb = per_rs["reference dt=5e-05"];
  EXPECT_NEAR(err["segregation_order_cg"], std::fabs((cb[0].first + cb[1].first) / 2 - (ca[0].first + ca[1].first) / 2), 1e-7);
  EXPECT_NEAR(err["stripe_count_rs"], std::fabs((cb[0].second + cb[1].second) / 2.0 - (ca[0].second + ca[1].second) / 2.0), 1e-9);
  fs::remove_all(out);
}

// The same command on the same folder continues the segregation stage: a
// kept run is reused, a missing or unreadable one is run again and gives
// the same numbers (the same initial state and noise); another run length
// on that folder is refused before any work, and --force starts afresh.
TEST(AccuracyCommand, SegregationStageContinuesOnTheSameFolder) {
  namespace fs = std::filesystem;
  const fs::path out = fresh_dir("accuracy_continue");
  const std::string base = std::string(TRAYSEG_BINARY) + " accuracy --scenario " + kStripes + " --out " + out.string() +
                           " --reference-dt 2.5e-5 5e-5 --box2d-dt 1e-3 --box2d-iterations 8 --box2d-substeps 1"
                           " --no-lammps --no-statistical --cost-seconds 0.05 --phases 2"
                           " --segregation reference:2.5e-5 reference:5e-5 --segregation-seeds 2 --segregation-first-seed 3";
  const std::string cmd = base + " --segregation-time 0.3 2>&1; echo rc=$?";
  auto runs_without_wall = [&]() {  // segregation.csv rows without the wall time column
    std::ifstream f(out / "segregation.csv");
    std::vector<std::string> rows;
    std::string line;
    while (std::getline(f, line)) {
      std::vector<std::string> c;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) c.push_back(cell);
      if (c.size() > 7) c.erase(c.begin() + 7);
      std::string joined;
      for (const std::string& x : c) joined += x + ",";
      rows.push_back(joined);
    }
    return rows;
  };
  const std::string first = run_capture(cmd);
  ASSERT_NE(first.find("rc=0"), std::string::npos) << first;
  EXPECT_NE(first.find("4 of 4 runs to go"), std::string::npos) << first;
  const fs::path kept = out / "segregation_runs";
  EXPECT_TRUE(fs::exists(out / "accuracy.json"));
  for (const char* f : {"reference_dt_2.5e-05_seed3.json", "reference_dt_2.5e-05_seed4.json",
                        "reference_dt_5e-05_seed3.json", "reference_dt_5e-05_seed4.json"})
    EXPECT_TRUE(fs::exists(kept / f)) << f;
  const std::vector<std::string> before = runs_without_wall();
  ASSERT_EQ(before.size(), 5u);
  // One run lost, one cut in half: both run again, the other two reused.
  fs::remove(kept / "reference_dt_5e-05_seed4.json");
  {
    std::stringstream whole;
    whole << std::ifstream(kept / "reference_dt_2.5e-05_seed3.json").rdbuf();
    std::ofstream(kept / "reference_dt_2.5e-05_seed3.json") << whole.str().substr(0, whole.str().size() / 2);
  }
  const std::string again = run_capture(cmd);
  ASSERT_NE(again.find("rc=0"), std::string::npos) << again;
  EXPECT_NE(again.find("2 of 4 runs kept"), std::string::npos) << again;
  EXPECT_NE(again.find("2 of 4 runs to go"), std::string::npos) << again;
  EXPECT_NE(again.find("cannot be read"), std::string::npos) << again;
  EXPECT_EQ(runs_without_wall(), before);
  // All kept: nothing runs.
  const std::string third = run_capture(cmd);
  ASSERT_NE(third.find("rc=0"), std::string::npos) << third;
  EXPECT_NE(third.find("4 of 4 runs kept"), std::string::npos) << third;
  EXPECT_EQ(third.find("runs to go"), std::string::npos) << third;
  EXPECT_EQ(runs_without_wall(), before);
  // Another run length: refused before any work, the kept runs untouched.
  const std::string other = run_capture(base + " --segregation-time 0.2 2>&1; echo rc=$?");
  EXPECT_NE(other.find("rc=2"), std::string::npos) << other;
  EXPECT_NE(other.find("cannot be continued"), std::string::npos) << other;
  EXPECT_EQ(other.find("accuracy: "), std::string::npos) << other;
  EXPECT_TRUE(fs::exists(kept / "reference_dt_5e-05_seed4.json"));
  // With --force it starts afresh: no run of the 0.3 s stage is reused.
  const std::string forced = run_capture(base + " --segregation-time 0.2 --force 2>&1; echo rc=$?");
  ASSERT_NE(forced.find("rc=0"), std::string::npos) << forced;
  EXPECT_NE(forced.find("4 of 4 runs to go"), std::string::npos) << forced;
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

TEST(AccuracyCommand, RefusesPhasesOutOfRange) {
  for (const char* n : {"0", "-3", "20000"}) {
    const std::string log = run_capture(std::string(TRAYSEG_BINARY) + " accuracy --scenario " + TRAYSEG_SOURCE_DIR +
                                        "/scenarios/stripes.toml --out /tmp/trayseg_accuracy_never --phases " + n +
                                        " --no-progress 2>&1; echo rc=$?");
    EXPECT_NE(log.find(std::string("--phases ") + n + ": allowed 1..10000"), std::string::npos) << log;
    EXPECT_NE(log.find("rc=2"), std::string::npos) << log;
    EXPECT_FALSE(std::filesystem::exists("/tmp/trayseg_accuracy_never"));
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
