// stationarity(): when a run's stripe count and order have stopped changing,
// on built series: a coarsening run that settles, one still coarsening, a
// plateau shorter than the window, flickers, a drifting order, bad input.
#include "physics/analysis/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace trayseg::test {
namespace {

struct Series {
  std::vector<double> t;
  std::vector<int> count;
  std::vector<double> order;
};

// Frames every `dt` s from 0 to `end` s; count(t) and order(t) given.
template <class Count, class Order>
Series series(double end, double dt, Count count, Order order) {
  Series s;
  for (int k = 0; k * dt <= end + 1e-9; ++k) {
    const double t = k * dt;
    s.t.push_back(t);
    s.count.push_back(count(t));
    s.order.push_back(order(t));
  }
  return s;
}

double flat(double) { return 0.6; }

StationarityOptions options(double window, double agreement = 0.9, double drift = 0.05) {
  StationarityOptions o;
  o.window = window;
  o.agreement = agreement;
  o.order_drift = drift;
  return o;
}

TEST(Stationarity, CoarseningThatSettlesIsStationarySinceTheLastMerger) {
  // 5 -> 3 at 90 s -> 2 at 400 s, then 2 to 1000 s.
  const Series s = series(1000, 1, [](double t) { return t < 90 ? 5 : t < 400 ? 3 : 2; }, flat);
  const Stationarity r = stationarity(s.t, s.count, s.order);
  ASSERT_TRUE(r.stationary) << r.reason;
  EXPECT_DOUBLE_EQ(r.since, 400);
  EXPECT_EQ(r.count, 2);
  EXPECT_DOUBLE_EQ(r.share, 1);
  EXPECT_TRUE(r.reason.empty());
}

TEST(Stationarity, APlateauShorterThanTheWindowIsNotStationary) {
  // The last merger 250 s before the end: the window is 500 s.
  const Series s = series(650, 1, [](double t) { return t < 400 ? 3 : 2; }, flat);
  const Stationarity r = stationarity(s.t, s.count, s.order);
  EXPECT_FALSE(r.stationary);
  EXPECT_TRUE(std::isnan(r.since));
  EXPECT_NE(r.reason.find("stripe count changes"), std::string::npos) << r.reason;
  // A window of 200 s passes the same run, since 400 s.
  const Stationarity w = stationarity(s.t, s.count, s.order, options(200));
  ASSERT_TRUE(w.stationary) << w.reason;
  EXPECT_DOUBLE_EQ(w.since, 400);
}

TEST(Stationarity, FlickersBelowTheAgreementPass) {
  // Count 2, with one frame in 20 at 3 (5%): stationary from the start.
  const Series s = series(600, 1, [](double t) { return int(t) % 20 == 7 ? 3 : 2; }, flat);
  const Stationarity r = stationarity(s.t, s.count, s.order);
  ASSERT_TRUE(r.stationary) << r.reason;
  EXPECT_DOUBLE_EQ(r.since, 0);
  EXPECT_EQ(r.count, 2);
  EXPECT_NEAR(r.share, 0.95, 0.01);
  // One frame in 5 at 3 (20%) is above the 10% allowed: never stationary.
  const Series f = series(600, 1, [](double t) { return int(t) % 5 == 2 ? 3 : 2; }, flat);
  const Stationarity q = stationarity(f.t, f.count, f.order);
  EXPECT_FALSE(q.stationary);
  EXPECT_NEAR(q.share, 0.8, 0.01);
}

TEST(Stationarity, AStretchStartsAtItsOwnCount) {
  // A flicker frame at 3 just after the merger to 2: the stretch starts at
  // the first frame at 2, not at the flicker.
  const Series s = series(800, 1, [](double t) { return t < 300 ? 3 : t == 301 ? 3 : 2; }, flat);
  const Stationarity r = stationarity(s.t, s.count, s.order);
  ASSERT_TRUE(r.stationary) << r.reason;
  EXPECT_DOUBLE_EQ(r.since, 300);
}

TEST(Stationarity, ADriftingOrderIsNotStationary) {
  // Constant count, order rising 0.3 -> 0.6 until 600 s, then level.
  auto rising = [](double t) { return t < 600 ? 0.3 + 0.0005 * t : 0.6; };
  const Series s = series(1000, 1, [](double) { return 2; }, rising);
  const Stationarity r = stationarity(s.t, s.count, s.order);
  ASSERT_TRUE(r.stationary) << r.reason;
  // The stretch from t_s to 1000 s: the first half's mean is below the
  // second's (0.6) by 0.0512 at t_s = 340 s and by 0.048 at 350 s.
  EXPECT_GT(r.since, 340);
  EXPECT_LE(r.since, 350);
  EXPECT_LE(std::abs(r.order_change), 0.05);
  // Rising to the end: never stationary, and the reason says so.
  const Series d = series(1000, 1, [](double) { return 2; }, [](double t) { return 0.0005 * t; });
  const Stationarity q = stationarity(d.t, d.count, d.order);
  EXPECT_FALSE(q.stationary);
  EXPECT_NE(q.reason.find("order_cg drifts"), std::string::npos) << q.reason;
}

TEST(Stationarity, ARunShorterThanTheWindowIsNotStationary) {
  const Series s = series(100, 0.5, [](double) { return 3; }, flat);
  const Stationarity r = stationarity(s.t, s.count, s.order);
  EXPECT_FALSE(r.stationary);
  EXPECT_NE(r.reason.find("less than the window of 500 s"), std::string::npos) << r.reason;
  const Stationarity e = stationarity({}, {}, {});
  EXPECT_FALSE(e.stationary);
}

TEST(Stationarity, RefusesMismatchedOrUnorderedSeriesAndBadOptions) {
  EXPECT_THROW(stationarity({0, 1}, {1}, {0.5, 0.5}), std::invalid_argument);
  EXPECT_THROW(stationarity({0, 1}, {1, 1}, {0.5}), std::invalid_argument);
  EXPECT_THROW(stationarity({0, 0}, {1, 1}, {0.5, 0.5}), std::invalid_argument);
  EXPECT_THROW(stationarity({1, 0}, {1, 1}, {0.5, 0.5}), std::invalid_argument);
  EXPECT_THROW(stationarity({0}, {1}, {0.5}, options(0)), std::invalid_argument);
  EXPECT_THROW(stationarity({0}, {1}, {0.5}, options(300, 0)), std::invalid_argument);
  EXPECT_THROW(stationarity({0}, {1}, {0.5}, options(300, 1.5)),
               std::invalid_argument);
  EXPECT_THROW(stationarity({0}, {1}, {0.5}, options(300, 0.9, -1)),
               std::invalid_argument);
}

// StationarySeries keeps a frame only after the last one kept and with a
// finite order, and its result is stationarity() of what it kept.
TEST(Stationarity, SeriesLeavesOutRepeatedUnorderedAndUndefinedFrames) {
  const Series s = series(1000, 1, [](double t) { return t < 200 ? 3 : 4; }, flat);
  StationarySeries kept;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    kept.add(s.t[k], s.count[k], s.order[k]);
    kept.add(s.t[k], 9, 0.1);                                    // the same time again
    if (k > 0) kept.add(s.t[k - 1], 9, 0.1);                     // an earlier time
    kept.add(s.t[k] + 0.25, 9, std::nan(""));                   // no order
  }
  EXPECT_EQ(kept.size(), s.t.size());
  const Stationarity a = kept.result({}), b = stationarity(s.t, s.count, s.order);
  EXPECT_TRUE(b.stationary);
  EXPECT_EQ(a.stationary, b.stationary);
  EXPECT_EQ(a.since, b.since);
  EXPECT_EQ(a.count, 4);
  EXPECT_EQ(a.share, b.share);
}

}  // namespace
}  // namespace trayseg::test
