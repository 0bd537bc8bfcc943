#include "bench.hpp"

#include "initial_state.hpp"
#include "observables.hpp"
#include "run.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

namespace trayseg {

int bench_command(const BenchOptions& o) {
  using clock = std::chrono::steady_clock;
  Scenario s;
  DiscState init;
  try {
    s = load_scenario(o.scenario, o.overrides);
    init = build_initial_state(s);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const double n = double(init.size());
  // Warm up past the first contacts: the mixture at rest has none.
  DiscState warm;
  {
    auto b = make_backend(s, init, 1);
    b->advance(std::uint64_t(0.2 / s.backend_dt()));
    b->read_state(warm);
  }
  // Calibrate the number of steps from a short single-thread run.
  std::uint64_t steps;
  {
    auto b = make_backend(s, warm, 1);
    const auto t0 = clock::now();
    b->advance(2000);
    const double w = std::chrono::duration<double>(clock::now() - t0).count();
    steps = std::max<std::uint64_t>(2000, std::uint64_t(2000 * o.seconds / w));
  }
  std::printf("bench: %s, backend %s, %zu discs, dt = %g s, %llu steps per measurement\n",
              s.source.c_str(), s.backend.c_str(), init.size(), s.backend_dt(),
              static_cast<unsigned long long>(steps));
  std::map<int, double> best;
  std::map<int, std::uint64_t> hash;
  for (int r = 0; r < o.rounds; ++r) {
    for (int t : o.threads) {
      auto b = make_backend(s, warm, t);
      const auto t0 = clock::now();
      b->advance(steps);
      const double w = std::chrono::duration<double>(clock::now() - t0).count();
      DiscState end;
      b->read_state(end);
      hash[t] = state_hash(end);
      const double rate = double(steps) * n / w;
      best[t] = std::max(best[t], rate);
      std::printf("  round %d  threads %d  %.3g particle-steps/s  %.2f s wall per simulated s  hash %016llx\n",
                  r + 1, t, rate, w / (double(steps) * s.backend_dt()),
                  static_cast<unsigned long long>(hash[t]));
    }
  }
  const int t1 = o.threads.front();
  bool same = true;
  for (int t : o.threads) {
    same = same && hash[t] == hash[t1];
    std::printf("best: threads %d  %.3g particle-steps/s  (x%.2f of %d thread%s)\n", t, best[t],
                best[t] / best[t1], t1, t1 == 1 ? "" : "s");
  }
  std::printf("final states %s across thread counts\n", same ? "bit-identical" : "DIFFER");
  return same ? 0 : 1;
}

}  // namespace trayseg
