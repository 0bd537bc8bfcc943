// Speed of the Box2D backend on the stripes scene (993 discs) for a few
// option sets, and the overlaps of a dense scene near jamming. Formerly the
// DISABLED_Box2DBenchmark tests of tests/test_box2d.cpp.
//
// Each iteration advances the scene by 0.1 s of simulated time through a
// Simulation (the driver every command uses; its guard checks once per
// iteration). Reported: items_per_second = body-steps per second (discs x
// model steps) of CPU time, and counters: us_per_body_step (wall), own_share
// (share of the backend's time outside b2World::Step), resyncs per
// body-step, max_overlap (largest overlap / min D seen at iteration ends),
// wall_reach (deepest reach past a wall / D), outside, clamped. A disc that
// leaves the tray or a guard stop ends the benchmark with an error.
#include "app/driver/backend_factory.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/box2d/box2d_backend.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace trayseg {
namespace {

constexpr double kChunk = 0.1;  // simulated time per benchmark iteration (s)

// The stripes scene of scenarios/stripes.toml by its area fractions (1).
Scenario scene(double phi_small, double phi_big) {
  return parse_scenario("[species.big]\narea_fraction = " + std::to_string(phi_big) +
                            "\n[species.small]\narea_fraction = " + std::to_string(phi_small) + "\n",
                        "benchmark.toml", {});
}

void run_scene(benchmark::State& state, double phi_small, double phi_big, double dt,
               const Box2DOptions& options) {
  const Scenario sc = scene(phi_small, phi_big);
  const DiscState init = build_initial_state(sc);
  Model m = sc.model();
  m.dt = dt;
  BackendSpec spec;
  spec.name = "box2d";
  spec.box2d = options;
  SimulationOptions so;
  so.guard_every = steps_of(kChunk, dt);
  Simulation sim(make_backend(spec, m, init), so);
  const std::uint64_t chunk = sim.steps(kChunk);
  double max_overlap = 0, wall_reach = 0, wall_seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const Outcome out = sim.run_until(sim.step() + chunk);
    wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!out.ok()) {
      state.SkipWithError(out.message.c_str());
      return;
    }
    state.PauseTiming();
    max_overlap = std::max(max_overlap, sim.take_diagnostics().max_overlap);
    const DiscState& s = sim.state();
    for (std::size_t i = 0; i < s.size(); ++i)
      wall_reach = std::max({wall_reach, (0.5 * s.diameter[i] - s.y[i]) / s.diameter[i],
                             (s.y[i] + 0.5 * s.diameter[i] - m.Ly) / s.diameter[i]});
    state.ResumeTiming();
  }
  const Box2DStats st = box2d_stats(sim.backend());
  const double body_steps = double(init.size()) * double(chunk) * double(state.iterations());
  state.SetItemsProcessed(std::int64_t(body_steps));
  state.counters["discs"] = double(init.size());
  state.counters["us_per_body_step"] = 1e6 * wall_seconds / body_steps;
  state.counters["own_share"] = st.own_seconds / (st.own_seconds + st.step_seconds);
  state.counters["resyncs"] = double(st.resyncs) / double(init.size() * st.steps);
  state.counters["max_overlap"] = max_overlap;
  state.counters["wall_reach"] = wall_reach;
  state.counters["outside"] = double(st.outside);
  state.counters["clamped"] = double(st.clamped);
  if (st.outside > 0) state.SkipWithError("a disc left the tray");
}

// The stripes scene (Phi_s, Phi_b) = (0.34, 0.30), 993 discs, with drive and noise.
void BM_Box2DStripes(benchmark::State& state, double dt, Box2DOptions o) {
  run_scene(state, 0.34, 0.30, dt, o);
}

Box2DOptions iterations(int velocity, int position) {
  Box2DOptions o;
  o.velocity_iterations = velocity;
  o.position_iterations = position;
  return o;
}
Box2DOptions float_positions() {
  Box2DOptions o;
  o.double_positions = false;
  return o;
}
Box2DOptions substeps(int n) {
  Box2DOptions o;
  o.substeps = n;
  return o;
}

BENCHMARK_CAPTURE(BM_Box2DStripes, default_8_3_dt1e-3, 1e-3, Box2DOptions{})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Box2DStripes, default_8_3_dt1e-4, 1e-4, Box2DOptions{})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Box2DStripes, iterations_4_2_dt1e-3, 1e-3, iterations(4, 2))
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Box2DStripes, float_positions_dt1e-3, 1e-3, float_positions())
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Box2DStripes, substeps_2_dt1e-3, 1e-3, substeps(2))
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A dense mixture, (Phi_s, Phi_b) = (0.18, 0.62), total 0.80, near the
// jamming region (0.84) where box2d-notes.md saw overlaps of 5-15%. (The
// packing of this tree jams before 0.84.) Its counters max_overlap and
// wall_reach are the point.
void BM_Box2DDense(benchmark::State& state, double dt) {
  run_scene(state, 0.18, 0.62, dt, Box2DOptions{});
}

BENCHMARK_CAPTURE(BM_Box2DDense, dt1e-4, 1e-4)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Box2DDense, dt2e-4, 2e-4)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace trayseg
