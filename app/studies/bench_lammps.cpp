// `trayseg bench --lammps` (bench_parts.hpp): the reference backend on one
// thread against Debian's LAMMPS (one `lmp` process) on the bench scene,
// both from the same warmed-up state at the same dt, alternated round by
// round on the same core (the calling thread is pinned, and lmp inherits
// its mask), so that both see the same core and the same neighbours. The
// deck is the accuracy report's (app/studies/export_lammps.hpp) and
// LAMMPS's time is its own "Loop time": reading the deck is not counted.
#include "app/studies/bench_parts.hpp"

#include "app/studies/lammps_peer.hpp"
#include "physics/analysis/analysis.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace trayseg::bench_detail {

namespace fs = std::filesystem;

nlohmann::ordered_json bench_lammps(const BenchOptions& o, const Scenario& s, const DiscState& warm,
                                    const std::string& lmp) {
  using clock = std::chrono::steady_clock;
  const double n = double(warm.size()), dt = s.backend_dt();
  const fs::path work = fs::temp_directory_path() / ("trayseg-bench-lammps-" + std::to_string(::getpid()));
  const accuracy::LammpsPeer peer{lmp, work};
  const std::vector<int> cores = allowed_cores();
  const int core = cores.empty() ? -1 : cores.front();
  std::printf("lammps: %s, %zu discs, dt = %g s, one process against one reference thread, alternated on core %d\n",
              lmp.c_str(), warm.size(), dt, core);
  std::vector<double> ours, theirs, ratio;
  std::string failure;
  for (int r = 0; r < o.rounds && failure.empty(); ++r) {
    double rate = 0;
    accuracy::Cost c;
    const auto both = [&] {
      Simulation sim = bench_simulation(s, warm, 1);
      const auto t0 = clock::now();
      std::uint64_t steps = 0;
      while (std::chrono::duration<double>(clock::now() - t0).count() < o.seconds) {
        steps += 1000;
        run_to(sim, steps);
      }
      rate = double(steps) * n / std::chrono::duration<double>(clock::now() - t0).count();
      c = accuracy::measure_lammps_cost(peer, dt, s, warm, o.seconds, work / ("round" + std::to_string(r + 1)));
    };
    if (core < 0 || !on_core(core, both)) both();  // unpinned if no core can be pinned
    fs::remove_all(work / ("round" + std::to_string(r + 1)));
    if (!c.stable) failure = "the LAMMPS run of round " + std::to_string(r + 1) + " did not end in a sound state";
    ours.push_back(rate);
    theirs.push_back(c.particle_steps_per_s);
    ratio.push_back(rate / c.particle_steps_per_s);
    std::printf("  round %d  reference 1 thread %.3g particle-steps/s  LAMMPS %.3g  ratio x%.2f\n", r + 1, rate,
                c.particle_steps_per_s, ratio.back());
  }
  fs::remove_all(work);
  if (!failure.empty()) throw std::runtime_error("--lammps: " + failure);
  const double med = median(ratio);
  std::printf("reference against LAMMPS, same core, same rounds: median x%.2f (target: at least x10)\n", med);
  nlohmann::ordered_json j;
  j["lmp"] = lmp;
  j["core"] = core;
  j["reference_round_rates"] = ours;
  j["lammps_round_rates"] = theirs;
  j["ratio_rounds"] = ratio;
  j["ratio_median"] = med;
  return j;
}

}  // namespace trayseg::bench_detail
