// The simulation driver (app/driver/simulation.hpp): the time-to-steps
// conversion, the exact sampling grid, observers, and the guard that every
// command shares.
#include "app/driver/backend_factory.hpp"
#include "app/driver/simulation.hpp"
#include "tests/helpers.hpp"
#include "physics/analysis/observables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace trayseg {
namespace {

using test::add_disc;
using test::paper_model;

TEST(Driver, StepsOfIsTheNearestWholeStepAndRefusesNonsense) {
  EXPECT_EQ(steps_of(100.0, 6e-6), 16666667u);
  EXPECT_EQ(steps_of(0.0, 6e-6), 0u);
  EXPECT_EQ(steps_of(1.0, 0.3), 3u);
  EXPECT_THROW(steps_of(-1.0, 1e-3), std::invalid_argument);
  EXPECT_THROW(steps_of(std::nan(""), 1e-3), std::invalid_argument);
  EXPECT_THROW(steps_of(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(steps_of(1.0, 1e-300), std::invalid_argument);  // beyond any step count
}

// 0.1 s at dt = 6e-6 s is 16666.67 steps: the k-th sample is the nearest
// step to k * 0.1 s, so sample 300 (30 s) is within dt/2 of 30 s; a fixed
// 16667 steps between samples would put it 100 steps (0.6 ms) late.
TEST(Driver, CadenceIsAnExactGridWithoutDrift) {
  const double dt = 6e-6;
  const Cadence c(0.1, dt);
  std::uint64_t step = 0;
  for (int k = 1; k <= 300; ++k) {
    step = c.next_after(step);
    EXPECT_TRUE(c.due(step));
    EXPECT_FALSE(c.due(step + 1));
    EXPECT_FALSE(c.due(step - 1));
    EXPECT_LE(std::fabs(double(step) * dt - 0.1 * k), 0.5 * dt) << "sample " << k;
  }
  EXPECT_EQ(step, 5000000u);
  // A whole number of steps per sample gives the plain multiples.
  const Cadence w(0.06, dt);
  EXPECT_EQ(w.next_after(0), 10000u);
  EXPECT_EQ(w.next_after(10000), 20000u);
  EXPECT_EQ(w.next_after(19999), 20000u);
  EXPECT_FALSE(Cadence().active());
  EXPECT_EQ(Cadence().next_after(5), kNever);
}

// Records the steps at which it samples.
struct Recorder : Observer {
  Cadence c;
  bool at_end = false;
  std::vector<std::uint64_t> steps;
  std::vector<bool> had_diagnostics;
  std::uint64_t next_sample(std::uint64_t step) const override { return c.next_after(step); }
  bool samples_at_end() const override { return at_end; }
  bool wants_diagnostics() const override { return true; }
  void sample(const Frame& f) override {
    steps.push_back(f.step);
    had_diagnostics.push_back(f.diagnostics != nullptr);
  }
};

DiscState gas() {
  DiscState d;
  for (int k = 0; k < 40; ++k) add_disc(d, k % 2, k % 2 ? 0.7 : 1.0, 1.0 + 2.0 * (k % 20), 5.0 + 8.0 * (k / 20), 1.0, -2.0);
  return d;
}

TEST(Driver, ObserversSampleOnTheirGridAndAtTheEnd) {
  const Model m = paper_model(1e-4, true, true);
  Simulation sim(make_backend(BackendSpec{}, m, gas()));
  Recorder a, b;
  a.c = Cadence(0.0125, m.dt);  // 125 steps
  b.c = Cadence(0.01, m.dt);    // 100 steps
  b.at_end = true;
  sim.attach(a);
  sim.attach(b);
  ASSERT_TRUE(sim.start().ok());
  const Outcome r = sim.run_until(330);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.step, 330u);
  EXPECT_EQ(a.steps, (std::vector<std::uint64_t>{0, 125, 250}));
  EXPECT_EQ(b.steps, (std::vector<std::uint64_t>{0, 100, 200, 300, 330}));
  for (bool d : b.had_diagnostics) EXPECT_TRUE(d);
}

// The same run advanced in one call or in many gives the same bits, with
// observers stopping it at their samples in between.
TEST(Driver, StopsDoNotChangeBits) {
  const Model m = paper_model(1e-4, true, true);
  Simulation one(make_backend(BackendSpec{}, m, gas())), many(make_backend(BackendSpec{}, m, gas()));
  Recorder r;
  r.c = Cadence(0.0007, m.dt);
  many.attach(r);
  ASSERT_TRUE(one.run_until(2000).ok());
  for (std::uint64_t t = 17; t < 2000; t += 233) ASSERT_TRUE(many.run_until(t).ok());
  ASSERT_TRUE(many.run_until(2000).ok());
  EXPECT_EQ(state_hash(one.read_state()), state_hash(many.read_state()));
  EXPECT_GT(r.steps.size(), 200u);
}

// A blow-up (two discs pushed deep into each other at a time step far above
// the contact's stability limit) is stopped by the guard: the outcome names
// the disc, the step and the backend, and its exit code is 1.
TEST(Driver, GuardStopsABlowUpWithOneMessage) {
  Model m = test::frictionless(paper_model(2e-3, false, false));
  DiscState d;
  add_disc(d, 1, 0.7, 10.0, 10.0, 300.0, 0.0);
  add_disc(d, 1, 0.7, 10.8, 10.0, -300.0, 0.0);
  Simulation sim(make_backend(BackendSpec{}, m, d));
  const Outcome r = sim.run_until(2000);
  ASSERT_EQ(r.status, Outcome::Status::Stopped);
  EXPECT_EQ(r.exit_code(), 1);
  ASSERT_TRUE(r.trip.has_value());
  EXPECT_LT(r.trip->disc, 2u);
  EXPECT_LT(r.step, 2000u);
  EXPECT_EQ(r.message, describe(*r.trip, sim.state(), r.step, r.time, "reference"));
  EXPECT_NE(r.message.find("backend reference"), std::string::npos) << r.message;
}

// The guard checks on a fixed grid of steps: the trip is found at the same
// step however the run is chunked.
TEST(Driver, GuardTripsAtTheSameStepHoweverTheRunIsSplit) {
  Model m = test::frictionless(paper_model(2e-3, false, false));
  DiscState d;
  add_disc(d, 1, 0.7, 10.0, 10.0, 300.0, 0.0);
  add_disc(d, 1, 0.7, 10.8, 10.0, -300.0, 0.0);
  Simulation a(make_backend(BackendSpec{}, m, d)), b(make_backend(BackendSpec{}, m, d));
  const Outcome ra = a.run_until(5000);
  Outcome rb;
  for (std::uint64_t t = 37; rb.ok() && t <= 5000; t += 37) rb = b.run_until(t);
  ASSERT_FALSE(ra.ok());
  ASSERT_FALSE(rb.ok());
  // b also checks at the ends of its pieces, so it may find the trip earlier, never later.
  EXPECT_LE(rb.step, ra.step);
  EXPECT_EQ(ra.step % 100, 0u) << "not on the guard grid";
}

}  // namespace
}  // namespace trayseg
