// `trayseg accuracy`: the cost of a setting, timed on the scene.
#include "app/studies/accuracy_internal.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"

#include <chrono>

namespace trayseg::accuracy {

using namespace detail;

// ---- cost -------------------------------------------------------------------

Cost measure_cost(const Setting& s, const Model& scene, const DiscState& warm, double seconds) {
  using clock = std::chrono::steady_clock;
  Model m = scene;
  m.dt = s.dt;
  auto b = make_setting_backend(s, m, warm);
  std::size_t moving = 0;
  for (auto f : warm.fixed) moving += f ? 0 : 1;
  // Calibrate: double the step count until a run takes 5% of the budget.
  std::uint64_t k = 8;
  double w = 0;
  for (;;) {
    const auto t0 = clock::now();
    b->advance(k);
    w = std::chrono::duration<double>(clock::now() - t0).count();
    if (w > 0.05 * seconds || k > (1ull << 30)) break;
    k *= 2;
  }
  const std::uint64_t steps = std::max<std::uint64_t>(k, std::uint64_t(double(k) * seconds / std::max(w, 1e-9)));
  const auto t0 = clock::now();
  b->advance(steps);
  w = std::chrono::duration<double>(clock::now() - t0).count();
  Cost c;
  c.particle_steps_per_s = double(steps) * double(moving) / w;
  c.wall_per_sim_s = w / (double(steps) * s.dt);
  DiscState st;
  b->read_state(st);
  c.stable = !check_state(st, m, b->name(), guard_limits(0.0)).has_value();
  return c;
}

}  // namespace trayseg::accuracy
