// The Box2D backend's save/restore (issue 8): what it restores exactly and
// what differs. (The checkpoint file format: tests/app/io/test_checkpoint.cpp.)
#include "physics/box2d/box2d_backend.hpp"
#include "tests/helpers.hpp"
#include "app/setup/initial_state.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

// ---- Box2D save/restore.

Scenario box2d_scenario(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"run.backend=box2d"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", sets);
}

double max_distance(const DiscState& a, const DiscState& b, double Lx) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double dx = a.x[i] - b.x[i];
    dx -= Lx * std::round(dx / Lx);
    worst = std::max(worst, std::hypot(dx, a.y[i] - b.y[i]));
  }
  return worst;
}

// Everything save() holds comes back bit for bit: positions (double and
// float), velocities, step, accumulators (diagnostics), counters (stats).
TEST(Box2DCheckpoint, RestoreReproducesTheSavedStateExactly) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  auto a = make_backend(s, init, 1);
  a->set_fixed(5, true);
  a->advance(300);
  (void)a->take_diagnostics();
  a->advance(157);
  const std::vector<std::uint8_t> blob = a->save();
  auto b = make_backend(s, init, 1);
  b->set_fixed(5, true);
  b->restore(blob);
  EXPECT_EQ(b->step_count(), 457u);
  DiscState sa, sb;
  a->read_state(sa);
  b->read_state(sb);
  EXPECT_EQ(state_hash(sa), state_hash(sb));
  EXPECT_EQ(sa.fixed, sb.fixed);
  EXPECT_EQ(b->save(), blob);  // the float positions and velocities, ghosts, counters too
  const Box2DStats ta = box2d_stats(*a), tb = box2d_stats(*b);
  EXPECT_EQ(ta.wraps, tb.wraps);
  EXPECT_EQ(ta.ghosts, tb.ghosts);
  EXPECT_EQ(ta.resyncs, tb.resyncs);
  EXPECT_GT(ta.ghosts, 0u);
  const Diagnostics da = a->take_diagnostics(), db = b->take_diagnostics();
  EXPECT_EQ(da.elapsed, db.elapsed);
  EXPECT_EQ(da.wall_force_bottom, db.wall_force_bottom);
  EXPECT_EQ(da.wall_force_top, db.wall_force_top);
  EXPECT_EQ(da.fixed_force_x, db.fixed_force_x);
  EXPECT_EQ(da.max_overlap, db.max_overlap);
  EXPECT_GT(da.wall_force_bottom + da.wall_force_top, 0.0);
}

// Restoring is a function of the blob alone: into a fresh backend or into
// one that has run on, the continuation has the same bits.
TEST(Box2DCheckpoint, RestoreDoesNotDependOnTheRestoringBackend) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  auto a = make_backend(s, init, 1);
  a->advance(400);
  const std::vector<std::uint8_t> blob = a->save();
  auto fresh = make_backend(s, init, 1), used = make_backend(s, init, 1);
  used->advance(250);
  fresh->restore(blob);
  used->restore(blob);
  fresh->advance(600);
  used->advance(600);
  DiscState x, y;
  fresh->read_state(x);
  used->read_state(y);
  EXPECT_EQ(state_hash(x), state_hash(y));
}

// Free discs (drive and noise, no contacts; some cross the seam, so ghosts
// and wraps are restored too): the continuation is bit-identical.
TEST(Box2DCheckpoint, DiscsWithoutContactsContinueBitIdentically) {
  Model m = paper_model(1e-3, true, true);
  DiscState d;
  for (int k = 0; k < 40; ++k)  // 2 cm apart along x, rows 4 cm apart: no contacts in 3 s
    add_disc(d, k % 2, k % 2 ? 0.7 : 1.0, 0.5 + 2.0 * (k % 20) - (k < 20 ? 0.0 : 0.9), 6.0 + 8.0 * (k / 20),
             k % 2 ? 3.0 : -2.0, 0.0);
  auto whole = make_box2d_backend(m, d, {});
  whole->advance(1500);
  const std::vector<std::uint8_t> blob = whole->save();
  whole->advance(1500);
  auto resumed = make_box2d_backend(m, d, {});
  resumed->restore(blob);
  resumed->advance(1500);
  DiscState a, b;
  whole->read_state(a);
  resumed->read_state(b);
  const Box2DStats st = box2d_stats(*whole);
  std::printf("measured: free discs, box2d: wraps %llu, contacts %llu, max |dr| after restore %.3g cm\n",
              static_cast<unsigned long long>(st.wraps), static_cast<unsigned long long>(st.contacts),
              max_distance(a, b, m.Lx));
  EXPECT_GT(st.wraps, 0u);
  EXPECT_EQ(state_hash(a), state_hash(b));
}

// A dense state (stripes, (0.34, 0.30), dt 1e-3): the continuation departs
// from the uninterrupted run, starting at float rounding (the solver visits
// the contacts in another order), then grows as chaos does; the temperatures
// of the two runs over steps 1000-3000 after the restore are printed for
// comparison.
TEST(Box2DCheckpoint, DenseStateDepartsByRoundingOnly) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  const Model m = s.model();
  auto whole = make_backend(s, init, 1);
  whole->advance(1000);
  const std::vector<std::uint8_t> blob = whole->save();
  auto resumed = make_backend(s, init, 1);
  resumed->restore(blob);
  double first = 0;
  EnergyMoments ew, er;
  std::printf("measured: box2d dense continuation, max |dr| (cm) after n steps:");
  for (int k = 1; k <= 3000; ++k) {
    whole->advance(1);
    resumed->advance(1);
    DiscState a, b;
    whole->read_state(a);
    resumed->read_state(b);
    const double dr = max_distance(a, b, m.Lx);
    if (k == 1) first = dr;
    if (k == 1 || k == 10 || k == 100 || k == 1000 || k == 3000) std::printf(" %d: %.3g", k, dr);
    if (k > 1000 && k % 10 == 0) {
      ew.add(a, m);
      er.add(b, m);
    }
  }
  std::printf("\n");
  std::printf("measured: box2d dense continuation, kT_big %.4f vs %.4f, kT_small %.4f vs %.4f erg (steps 1000-3000)\n",
              ew.mean(0), er.mean(0), ew.mean(1), er.mean(1));
  // One step after the restore, the difference is float rounding of a few
  // contacts: far below the overlap Box2D leaves (b2_linearSlop 0.005 cm),
  // but not zero (the contact cache is not restored).
  EXPECT_GT(first, 0.0);
  EXPECT_LT(first, 1e-4);
}

TEST(Box2DCheckpoint, RefusesABlobThatDoesNotFit) {
  const Scenario s = box2d_scenario();
  const DiscState init = build_initial_state(s);
  auto b = make_backend(s, init, 1);
  b->advance(10);
  std::vector<std::uint8_t> blob = b->save();
  const DiscState before = [&] { DiscState x; b->read_state(x); return x; }();
  std::vector<std::uint8_t> cut(blob.begin(), blob.begin() + std::ptrdiff_t(blob.size() / 2));
  EXPECT_THROW(b->restore(cut), std::runtime_error);
  DiscState fewer = init;
  fewer.resize(init.size() - 1);
  auto c = make_backend(s, fewer, 1);
  EXPECT_THROW(c->restore(blob), std::runtime_error);
  // Other settings (here substeps) or another backend's blob.
  auto d = make_backend(box2d_scenario({"box2d.substeps=2"}), init, 1);
  EXPECT_THROW(d->restore(blob), std::runtime_error);
  auto ref = make_backend(load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {}), init, 1);
  EXPECT_THROW(b->restore(ref->save()), std::runtime_error);
  EXPECT_THROW(ref->restore(blob), std::runtime_error);
  // A refused blob leaves the backend as it was.
  DiscState after;
  b->read_state(after);
  EXPECT_EQ(state_hash(before), state_hash(after));
  EXPECT_EQ(b->step_count(), 10u);
}

}  // namespace
}  // namespace trayseg::test
