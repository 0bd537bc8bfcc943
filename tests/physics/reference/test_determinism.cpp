// The same scenario and seed give the same bits on 1, 2 and 3 threads (993
// discs: two threads own about 497 and 496 of them).
#include "physics/reference/threads.hpp"
#include "physics/reference/tick_histogram.hpp"
#include "tests/helpers.hpp"
#include "app/setup/initial_state.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace trayseg::test {
namespace {

TEST(Determinism, ThreadCountDoesNotChangeBits) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  ASSERT_EQ(init.size(), 306u + 687u);
  std::vector<std::uint64_t> hashes;
  std::vector<double> bottom, top;
  // Three threads on two cores as well: more threads than cores must give
  // the same bits (and must not hang: the waits fall back to sleeping).
  for (int threads : {1, 2, 3}) {
    auto b = make_backend(s, init, threads);
    // 0.05 s: about 8000 steps, with collisions, neighbour-list rebuilds and noise.
    b->advance(3000);
    b->advance(5333);
    DiscState end;
    b->read_state(end);
    hashes.push_back(state_hash(end));
    const Diagnostics d = b->take_diagnostics();
    bottom.push_back(d.wall_force_bottom);
    top.push_back(d.wall_force_top);
  }
  for (std::size_t k = 1; k < hashes.size(); ++k) {
    EXPECT_EQ(hashes[0], hashes[k]) << "threads " << k + 1;
    EXPECT_EQ(bottom[0], bottom[k]) << "threads " << k + 1;
    EXPECT_EQ(top[0], top[k]) << "threads " << k + 1;
  }
  EXPECT_GT(bottom[0], 0.0);  // discs did press on the wall: the sums compared are not all zero
}

// The contact forces as one loop over the list entries (from
// ReferenceOptions::one_loop_from discs per thread) give the bits of the
// loop per disc, on 1 and 2 threads, with held discs and walls.
TEST(Determinism, OneLoopForcesGiveTheBitsOfTheLoopPerDisc) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  for (int threads : {1, 2}) {
    std::vector<std::uint64_t> hashes;
    std::vector<Diagnostics> diag;
    for (std::size_t from : {std::size_t(0), std::numeric_limits<std::size_t>::max()}) {
      BackendSpec spec = backend_spec(s, threads);
      spec.reference.one_loop_from = from;
      auto b = make_backend(spec, s.model(), init);
      for (std::size_t disc : {0u, 500u}) b->set_fixed(disc, true);
      b->advance(5000);  // about 0.03 s: contacts, walls, rebuilds
      DiscState end;
      b->read_state(end);
      hashes.push_back(state_hash(end));
      diag.push_back(b->take_diagnostics());
    }
    EXPECT_EQ(hashes[0], hashes[1]) << "threads " << threads;
    EXPECT_EQ(diag[0].wall_force_bottom, diag[1].wall_force_bottom) << "threads " << threads;
    EXPECT_EQ(diag[0].wall_force_top, diag[1].wall_force_top) << "threads " << threads;
    EXPECT_EQ(diag[0].fixed_force_x, diag[1].fixed_force_x) << "threads " << threads;
    EXPECT_EQ(diag[0].fixed_force_y, diag[1].fixed_force_y) << "threads " << threads;
    EXPECT_GT(diag[0].wall_force_bottom, 0.0);  // the wall terms were exercised
  }
}

// Sweeps of several steps (ReferenceOptions::sweep_steps, from sweep_from
// discs per thread) give the bits of one step at a time, on 1 to 3
// threads, with held discs, walls, blocks that end inside a sweep, and
// sweeps done again step by step for a list rebuild. (A thread's range
// must be 2 k reach discs long for sweeps of k steps, and the list of the
// 993-disc tray reaches about 45 discs: on 2 threads a range of the
// uneven splits of a busy machine may be too short for sweeps of 4, on 3
// threads for sweeps of 3.)
TEST(Determinism, SweepsGiveTheBitsOfOneStepAtATime) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  for (int threads : {1, 2, 3}) {
    for (int k : {2, 3, 4, 8}) {
      if (threads > 1 && threads + k > 5) continue;
      std::vector<std::uint64_t> hashes;
      std::vector<Diagnostics> diag;
      SweepCounts counts;
      for (std::size_t from : {std::size_t(0), std::numeric_limits<std::size_t>::max()}) {
        BackendSpec spec = backend_spec(s, threads);
        spec.reference.sweep_from = from;
        spec.reference.sweep_steps = k;
        auto b = make_backend(spec, s.model(), init);
        for (std::size_t disc : {0u, 500u}) b->set_fixed(disc, true);
        for (std::uint64_t n : {2501u, 1u, 2498u}) b->advance(n);  // about 0.03 s: contacts, walls, rebuilds
        DiscState end;
        b->read_state(end);
        hashes.push_back(state_hash(end));
        diag.push_back(b->take_diagnostics());
        if (from == 0) counts = sweep_counts(*b);
      }
      const std::string where = "threads " + std::to_string(threads) + ", steps per sweep " + std::to_string(k);
      EXPECT_EQ(hashes[0], hashes[1]) << where;
      EXPECT_EQ(diag[0].wall_force_bottom, diag[1].wall_force_bottom) << where;
      EXPECT_EQ(diag[0].wall_force_top, diag[1].wall_force_top) << where;
      EXPECT_EQ(diag[0].fixed_force_x, diag[1].fixed_force_x) << where;
      EXPECT_EQ(diag[0].fixed_force_y, diag[1].fixed_force_y) << where;
      EXPECT_GT(diag[0].wall_force_bottom, 0.0);  // the wall terms were exercised
      // Most steps ran in sweeps, and some sweeps met a rebuild.
      EXPECT_GT(counts.sweeps * std::uint64_t(k), 4000u) << where;
      EXPECT_GT(counts.replays, 0u) << where;
    }
  }
}

// The tightest fit of a sweep: a ring of 8 discs along x, each touching
// the next (the list reaches 1 index around the ring), in sweeps of 4
// steps, whose range is exactly 2 k reach = 8 discs long: every disc is
// in a wedge from the second step on. Sweeps of 2 and 3 steps too.
TEST(Determinism, SweepsOfTheTightestFitGiveTheBitsOfOneStepAtATime) {
  Model m = paper_model(2e-5, true, true);
  m.Lx = 8 * 0.98;  // 8 discs of 1 cm, pressed 0.02 cm into each other and into the wall y = 0
  DiscState d;
  for (int k = 0; k < 8; ++k) add_disc(d, 0, 1.0, 0.98 * k + 0.1, 0.49, 0.0, 0.0);
  for (int k : {2, 3, 4}) {
    std::vector<std::uint64_t> hashes;
    std::vector<double> wall;
    SweepCounts counts;
    for (std::size_t from : {std::size_t(0), std::numeric_limits<std::size_t>::max()}) {
      ReferenceOptions o;
      o.sweep_from = from;
      o.sweep_steps = k;
      auto b = make_reference_backend(m, d, o);
      EXPECT_GT(b->max_overlap(), 0.01);  // they press on each other: there are forces to get right
      b->advance(4001);  // 0.08 s: the tray carries them some 2 cm, so lists are rebuilt
      DiscState end;
      b->read_state(end);
      hashes.push_back(state_hash(end));
      wall.push_back(b->take_diagnostics().wall_force_bottom);
      if (from == 0) counts = sweep_counts(*b);
    }
    EXPECT_EQ(hashes[0], hashes[1]) << "steps per sweep " << k;
    EXPECT_EQ(wall[0], wall[1]) << "steps per sweep " << k;
    EXPECT_GT(wall[0], 0.0);
    EXPECT_GT(counts.sweeps * std::uint64_t(k), 3000u) << "steps per sweep " << k;
    EXPECT_GT(counts.replays, 0u) << "steps per sweep " << k;
  }
}

// Discs held in place (the depletion scene's pair) on several threads: the
// force on each held disc, averaged over the run, has the same bits too.
// Each thread keeps a step's wall and held-disc forces apart until the
// step's forces are final (the inner forces are computed again after a
// rebuild), so this also checks that none counts twice.
TEST(Determinism, HeldDiscForcesDoNotDependOnThreadCount) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  std::vector<std::vector<double>> fx, fy;
  std::vector<std::uint64_t> hashes;
  for (int threads : {1, 2, 3}) {
    auto b = make_backend(s, init, threads);
    for (std::size_t disc : {0u, 100u, 500u, 900u}) b->set_fixed(disc, true);
    b->advance(4000);
    DiscState end;
    b->read_state(end);
    hashes.push_back(state_hash(end));
    const Diagnostics d = b->take_diagnostics();
    ASSERT_EQ(d.fixed_index.size(), 4u);
    fx.push_back(d.fixed_force_x);
    fy.push_back(d.fixed_force_y);
  }
  for (std::size_t k = 1; k < hashes.size(); ++k) {
    EXPECT_EQ(hashes[0], hashes[k]) << "threads " << k + 1;
    EXPECT_EQ(fx[0], fx[k]) << "threads " << k + 1;
    EXPECT_EQ(fy[0], fy[k]) << "threads " << k + 1;
  }
  double most = 0;  // the held discs were pushed: the forces compared are not all zero
  for (std::size_t i = 0; i < fx[0].size(); ++i) most = std::max({most, std::abs(fx[0][i]), std::abs(fy[0][i])});
  EXPECT_GT(most, 0.0);
}

// The reference times its phases for `trayseg bench`: every phase of a
// step is named, each took time (the run rebuilds its list), and together
// they account for the steps' time: per thread, and the rebuilds (which one
// thread does while the others wait) once. Nothing a step does is left out
// or counted twice; only starting and ending the block (the worker pool's
// gate) lie outside them.
TEST(Determinism, ReferenceProfileNamesEachPhaseOfAStep) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  for (int threads : {1, 2}) {
    auto b = make_backend(s, init, threads);
    EXPECT_TRUE(b->profile().empty()) << "no step yet";
    const std::uint64_t steps = 6000, t0 = read_ticks();
    b->advance(steps);
    const double measured = double(read_ticks() - t0);  // the profile's ticks
    const auto p = b->profile();
    std::vector<std::string> names;
    double sum = 0;  // ticks per step
    for (const auto& ph : p) {
      names.push_back(ph.phase);
      if (ph.phase == "waiting at the step barrier") {  // the one phase with a per-step distribution
        EXPECT_GT(ph.p99, 0.0);
        EXPECT_LE(ph.median, ph.p90);
        EXPECT_LE(ph.p90, ph.p99);
      } else {
        EXPECT_GT(ph.ticks_per_step, 0.0) << ph.phase;
        EXPECT_EQ(ph.p99, 0.0) << ph.phase;
      }
      sum += ph.ticks_per_step;
    }
    // The phases lie inside the call: at most its ticks (0.2% more: the
    // cores' counters may differ slightly), and within 10% below (a worker
    // woken late at the gate; they came within 0.6% in runs on a loaded
    // two-core machine).
    EXPECT_GT(sum * double(steps), 0.9 * measured) << "threads " << threads;
    EXPECT_LT(sum * double(steps), 1.002 * measured) << "threads " << threads;
    std::vector<std::string> want = {"kick, drift, drag and noise", "contact forces"};
    if (threads > 1) want.push_back("waiting at the step barrier");
    want.push_back("neighbour-list rebuilds (one thread)");
    EXPECT_EQ(names, want) << "threads " << threads;
  }
}

// Splitting a run into chunks does not change it either.
TEST(Determinism, ChunkingDoesNotChangeBits) {
  Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  auto a = make_backend(s, init, 2), b = make_backend(s, init, 1);
  a->advance(4000);
  for (int k = 0; k < 40; ++k) b->advance(100);
  DiscState sa, sb;
  a->read_state(sa);
  b->read_state(sb);
  EXPECT_EQ(state_hash(sa), state_hash(sb));
}

// The uninterrupted run and the resumed one end in the same bits:
// positions, velocities and the wall-force accumulators.
void expect_same_end(Backend& whole, Backend& resumed) {
  DiscState a, b;
  whole.read_state(a);
  resumed.read_state(b);
  EXPECT_EQ(state_hash(a), state_hash(b));
  const Diagnostics da = whole.take_diagnostics(), db = resumed.take_diagnostics();
  EXPECT_EQ(da.wall_force_bottom, db.wall_force_bottom);
  EXPECT_EQ(da.wall_force_top, db.wall_force_top);
}

// A checkpoint taken mid-run and restored into a fresh backend (on another
// thread count) continues with the same bits as the uninterrupted run:
// positions, velocities and the wall-force accumulators.
TEST(Determinism, RestoredCheckpointContinuesBitIdentically) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  auto whole = make_backend(s, init, 1);
  whole->advance(3000);
  const Diagnostics d0 = whole->take_diagnostics();
  whole->advance(5000);
  std::vector<std::uint8_t> blob;
  {
    auto first = make_backend(s, init, 1);
    first->advance(3000);
    (void)first->take_diagnostics();
    first->advance(2000);
    blob = first->save();
  }
  auto resumed = make_backend(s, init, 2);
  resumed->restore(blob);
  EXPECT_EQ(resumed->step_count(), 5000u);
  resumed->advance(3000);
  expect_same_end(*whole, *resumed);
  EXPECT_GT(d0.elapsed, 0.0);
}

// The same with sweeps: saved from a run in sweeps of 8 steps on one
// thread, resumed in sweeps of 3 on two, against a run without sweeps.
TEST(Determinism, RestoredCheckpointContinuesBitIdenticallyInSweeps) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  auto spec = [&](int threads, std::size_t from, int k) {
    BackendSpec b = backend_spec(s, threads);
    b.reference.sweep_from = from;
    b.reference.sweep_steps = k;
    return b;
  };
  auto whole = make_backend(spec(1, std::numeric_limits<std::size_t>::max(), 8), s.model(), init);
  whole->advance(8003);
  std::vector<std::uint8_t> blob;
  {
    auto first = make_backend(spec(1, 0, 8), s.model(), init);
    first->advance(5001);
    blob = first->save();
    EXPECT_GT(sweep_counts(*first).sweeps, 500u);
  }
  auto resumed = make_backend(spec(2, 0, 3), s.model(), init);
  resumed->restore(blob);
  resumed->advance(3002);
  EXPECT_GT(sweep_counts(*resumed).sweeps, 0u);
  expect_same_end(*whole, *resumed);
}

// A blob from another state size, a truncated one, or one of other discs is refused.
TEST(Determinism, RestoreRefusesABlobThatDoesNotFit) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  auto b = make_backend(s, init, 1);
  std::vector<std::uint8_t> blob = b->save();
  blob.resize(blob.size() / 2);
  EXPECT_THROW(b->restore(blob), std::runtime_error);
  DiscState fewer = init;
  fewer.resize(init.size() - 1);
  auto c = make_backend(s, fewer, 1);
  EXPECT_THROW(c->restore(b->save()), std::runtime_error);
  // As many discs, other diameters (another seed's draw): refused, and the
  // backend is left as it was.
  const Scenario s2 = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {"run.seed=2"});
  const DiscState init2 = build_initial_state(s2);
  ASSERT_EQ(init2.size(), init.size());
  auto d = make_backend(s2, init2, 1);
  EXPECT_THROW(d->restore(b->save()), std::runtime_error);
  DiscState after;
  d->read_state(after);
  EXPECT_EQ(state_hash(after), state_hash(init2));
}

// The per-step histogram behind the profile's quantiles: each quantile
// within 12.5% (half its quarter-octave bin), and a few long steps move the
// 99% quantile but not the median.
TEST(Determinism, TickHistogramQuantilesAreWithinTheirBin) {
  TickHistogram h;
  EXPECT_EQ(h.quantile(0.5), 0.0) << "empty";
  for (std::uint64_t v = 1; v <= 10000; ++v) h.add(v);
  EXPECT_EQ(h.total(), 10000u);
  for (double q : {0.1, 0.5, 0.9, 0.99}) EXPECT_NEAR(h.quantile(q), q * 10000, 0.125 * q * 10000) << q;

  TickHistogram tail;
  for (int k = 0; k < 985; ++k) tail.add(700);
  for (int k = 0; k < 15; ++k) tail.add(30000);
  EXPECT_NEAR(tail.quantile(0.5), 700, 0.125 * 700);
  EXPECT_NEAR(tail.quantile(0.99), 30000, 0.125 * 30000);
  TickHistogram both = h;
  both.merge(tail);
  EXPECT_EQ(both.total(), 11000u);

  TickHistogram small;  // 0 to 3 have bins of their own; the largest counts do not overflow a bin
  for (std::uint64_t v : {0u, 1u, 2u, 3u, 3u}) small.add(v);
  small.add(~std::uint64_t(0));
  EXPECT_EQ(small.quantile(0.5), 2.5);
  EXPECT_GT(small.quantile(0.99), 1e18);
}

}  // namespace
}  // namespace trayseg::test
