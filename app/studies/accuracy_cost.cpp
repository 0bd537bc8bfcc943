// `trayseg accuracy`: the cost of a setting, timed on the scene.
#include "app/studies/accuracy_internal.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"
#include "app/driver/simulation.hpp"
#include "app/studies/study_sampler.hpp"

#include <chrono>

namespace trayseg::accuracy {

using namespace detail;

Cost measure_cost(const Setting& s, const Model& scene, const DiscState& warm, double seconds,
                  const GuardLimits& guard) {
  using clock = std::chrono::steady_clock;
  Model m = scene;
  m.dt = s.dt;
  Simulation sim(make_backend(backend_spec(s), m, warm), study_options(guard));
  std::size_t moving = 0;
  for (auto f : warm.fixed) moving += f ? 0 : 1;
  // Runs k more steps; `steps` and `w` (s) are what it ran and took.
  std::uint64_t steps = 0;
  double w = 0;
  auto timed = [&](std::uint64_t k) {
    const std::uint64_t from = sim.step();
    const auto t0 = clock::now();
    const Outcome r = sim.run_until(from + k);
    w = std::chrono::duration<double>(clock::now() - t0).count();
    steps = sim.step() - from;
    return r;
  };
  // Calibrate: double the step count until a run takes 5% of the budget.
  std::uint64_t k = 8;
  Outcome r;
  for (;;) {
    r = timed(k);
    if (!r.ok() || w > 0.05 * seconds || k > (1ull << 30)) break;
    k *= 2;
  }
  if (r.ok()) r = timed(std::max<std::uint64_t>(k, std::uint64_t(double(k) * seconds / std::max(w, 1e-9))));
  Cost c;
  c.particle_steps_per_s = double(steps) * double(moving) / w;
  c.wall_per_sim_s = w / (double(steps) * s.dt);
  c.stable = r.ok();
  if (!r.ok()) c.failure = r.message;
  return c;
}

}  // namespace trayseg::accuracy
