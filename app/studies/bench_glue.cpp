// `trayseg bench --box2d-glue` (bench_parts.hpp): what the Box2D backend's
// own work around b2World::Step costs -- the drag-and-noise update, the
// impulses read for the walls and fixed discs, the double-precision
// positions, the wrap and the ghosts of the seam -- against bare Steps of
// the same bodies (Box2DOptions::bare_steps) from the same state at the
// same dt. Both are timed by the backend itself around each model step
// (Box2DStats step_seconds + own_seconds), so the driver's guard checks
// and state reads count in neither. The bare Steps leave the model (no
// bath, no wrap), so each block starts again from the same warmed-up
// state and lasts only kBlock of simulated time: too short for a disc to
// reach the seam's unmade ghosts or wraps.
#include "app/studies/bench_parts.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/analysis/analysis.hpp"
#include "physics/box2d/box2d_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace trayseg::bench_detail {
namespace {

constexpr double kBlock = 0.02;               // simulated time of one timed block (s)
constexpr std::uint64_t kMinBlockSteps = 20;  // but at least this many steps (steps)
constexpr std::uint64_t kSettleSteps = 5;     // untimed steps first: Box2D makes its contacts in the first Step (steps)

// Times of one block (s): inside b2World::Step, and the rest of the backend's model steps.
struct BlockTime {
  double step = 0, own = 0;
};

BlockTime run_block(const Scenario& s, const DiscState& warm, bool bare, std::uint64_t steps) {
  BackendSpec spec = backend_spec(s, 1);
  spec.box2d.bare_steps = bare;
  SimulationOptions so;
  so.guard = guard_limits(s.init_max_overlap);
  Simulation sim(make_backend(spec, s.model(), warm), so);
  run_to(sim, kSettleSteps);
  const Box2DStats a = box2d_stats(sim.backend());
  run_to(sim, kSettleSteps + steps);
  const Box2DStats b = box2d_stats(sim.backend());
  return {b.step_seconds - a.step_seconds, b.own_seconds - a.own_seconds};
}

}  // namespace

Scenario glue_scenario(const BenchOptions& o) {
  std::vector<std::string> ov = o.overrides;
  ov.push_back("run.backend=box2d");
  try {
    return load_scenario(o.scenario, ov);
  } catch (const ScenarioError& e) {
    throw ScenarioError(std::string("--box2d-glue: ") + e.what());
  }
}

nlohmann::ordered_json bench_glue(const BenchOptions& o, const Scenario& s) {
  DiscState warm;
  {
    Simulation sim = bench_simulation(s, build_initial_state(s), 1);
    run_to(sim, sim.steps(kWarmup));
    warm = sim.state();
  }
  const std::uint64_t steps = std::max(kMinBlockSteps, steps_of(kBlock, s.backend_dt()));
  // Blocks per round: about o.seconds of full steps.
  const BlockTime probe = run_block(s, warm, false, steps);
  const int blocks = std::max(1, int(o.seconds / std::max(probe.step + probe.own, 1e-9)));
  std::printf("box2d glue: %s on Box2D, %zu discs, dt = %g s: %d blocks of %llu steps per round, each from the "
              "same state after %g s\n",
              s.source.c_str(), warm.size(), s.backend_dt(), blocks, static_cast<unsigned long long>(steps), kWarmup);
  // The overhead split in two, each as a share of the bare time: the
  // backend's own work outside b2World::Step, and what Step itself costs
  // more (the bath's velocities are another state to solve than the bare
  // Steps'; docs/speed.md has a probe).
  std::vector<double> full_t, bare_t, ratio, outside, inside;
  for (int r = 0; r < o.rounds; ++r) {
    BlockTime full, bare;
    // Block by block, alternating which goes first (A B B A ...): the
    // machine's speed changes within a second on this shared host.
    for (int b = 0; b < 2 * blocks; ++b) {
      const bool is_bare = (b % 2 == 1) == ((b / 2) % 2 == 0);
      const BlockTime t = run_block(s, warm, is_bare, steps);
      BlockTime& sum = is_bare ? bare : full;
      sum.step += t.step;
      sum.own += t.own;
    }
    full_t.push_back(full.step + full.own);
    bare_t.push_back(bare.step + bare.own);
    ratio.push_back(full_t.back() / bare_t.back());
    outside.push_back((full.own - bare.own) / bare_t.back());
    inside.push_back((full.step - bare.step) / bare_t.back());
    std::printf("  round %d  full steps %.4g s, bare Steps %.4g s: x%.3f = 1 + %.1f%% own work outside Step "
                "+ %.1f%% more inside Step\n",
                r + 1, full_t.back(), bare_t.back(), ratio.back(), 100 * outside.back(), 100 * inside.back());
  }
  const double med = median(ratio), out = median(outside), in = median(inside);
  std::printf("box2d glue: the full step costs x%.3f of bare b2World::Steps (median of %d rounds): %.1f%% overhead "
              "(target <= 10%%); %.1f%% of it outside Step, %.1f%% inside (medians)\n",
              med, o.rounds, 100 * (med - 1), 100 * out, 100 * in);
  nlohmann::ordered_json j;
  j["discs"] = warm.size();
  j["dt"] = s.backend_dt();
  j["steps_per_block"] = steps;
  j["blocks_per_round"] = blocks;
  j["full_seconds"] = full_t;
  j["bare_seconds"] = bare_t;
  j["ratio_rounds"] = ratio;
  j["ratio"] = med;
  j["overhead"] = med - 1;
  j["outside_step_rounds"] = outside;
  j["outside_step"] = out;
  j["inside_step_rounds"] = inside;
  j["inside_step"] = in;
  return j;
}

}  // namespace trayseg::bench_detail
