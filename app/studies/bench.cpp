#include "app/studies/bench.hpp"

#include "app/io/summary.hpp"
#include "app/studies/bench_parts.hpp"
#include "app/studies/lammps_peer.hpp"
#include "physics/analysis/analysis.hpp"

#include "app/setup/initial_state.hpp"
#include "physics/analysis/observables.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"
#include "app/driver/run.hpp"
#include "app/driver/simulation.hpp"

#include "physics/reference/threads.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace trayseg {
namespace bench_detail {

Simulation bench_simulation(const Scenario& s, const DiscState& init, int threads) {
  SimulationOptions so;
  so.guard = guard_limits(s.init_max_overlap);
  return Simulation(make_backend(s, init, threads), so);
}

void run_to(Simulation& sim, std::uint64_t to) {
  Outcome r = sim.run_until(to);
  if (!r.ok()) throw Stopped{std::move(r)};
}

// The cores this process may run on.
std::vector<int> allowed_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cores;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cores;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cores.push_back(c);
  return cores;
}

// Runs f with the calling thread pinned to one core, then restores its mask
// Returns false if the core cannot be pinned.
bool on_core(int core, const std::function<void()>& f) {
  cpu_set_t old, one;
  if (pthread_getaffinity_np(pthread_self(), sizeof old, &old) != 0) return false;
  CPU_ZERO(&one);
  CPU_SET(core, &one);
  if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) != 0) return false;
  f();
  pthread_setaffinity_np(pthread_self(), sizeof old, &old);
  return true;
}

}  // namespace bench_detail

namespace {
using bench_detail::allowed_cores;
using bench_detail::on_core;
using bench_detail::bench_simulation;
using bench_detail::run_to;
using bench_detail::Stopped;

// What one cache line costs to go from core a to core b and back: two
// threads pinned to a and b pass a counter back and forth through two
// lines. Returns (ticks of read_ticks(), ns) per round trip; zeros if a
// core cannot be pinned.
std::pair<double, double> core_round_trip(int a, int b) {
  constexpr int kTrips = 100000;
  struct alignas(64) Line { std::atomic<int> v{0}; };
  Line ping, pong;
  std::atomic<bool> pinned{true};
  std::thread echo([&] {
    if (!on_core(b, [&] {
          for (int i = 1; i <= kTrips; ++i) {
            while (ping.v.load(std::memory_order_acquire) != i) cpu_pause();
            pong.v.store(i, std::memory_order_release);
          }
        })) {
      pinned = false;
      pong.v.store(-1);
    }
  });
  std::uint64_t ticks = 0;
  double seconds = 0;
  const std::function<void()> trips = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t c0 = read_ticks();
    for (int i = 1; i <= kTrips && pinned; ++i) {
      ping.v.store(i, std::memory_order_release);
      while (pong.v.load(std::memory_order_acquire) != i && pinned) cpu_pause();
    }
    ticks = read_ticks() - c0;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const bool here = on_core(a, trips);
  if (!here) trips();  // unpinned, only so that the echo thread finishes
  echo.join();
  if (!here || !pinned) return {0, 0};
  return {double(ticks) / kTrips, 1e9 * seconds / kTrips};
}

// Throughput of `copies` independent single-thread runs at once, copy k
// pinned to cores[k]: each runs `make_run()`'s block of steps over and over
// until `seconds` of wall time have passed since all of them started, and
// its rate is its whole blocks over its own elapsed time (the block that
// crosses the window counts, so a block longer than the window on a slow
// or loaded machine gives a rate, not 0). Nothing is shared between the
// copies, so no threaded code can beat their sum on this machine.
double copies_at_once(const std::vector<int>& cores, int copies, double seconds,
                      const std::function<std::function<std::uint64_t()>()>& make_run) {
  using clock = std::chrono::steady_clock;
  std::vector<double> work(std::size_t(copies), 0.0);
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> pool;
  for (int k = 0; k < copies; ++k) {
    pool.emplace_back([&, k] {
      const std::function<void()> copy = [&, k] {
        auto block = make_run();  // set up before the clock starts
        ready.fetch_add(1);
        while (!go.load()) std::this_thread::yield();
        const auto t0 = clock::now();
        double done = 0, elapsed = 0;
        while (elapsed < seconds) {
          done += double(block());
          elapsed = std::chrono::duration<double>(clock::now() - t0).count();
        }
        work[std::size_t(k)] = done / elapsed;
      };
      if (!on_core(cores[std::size_t(k)], copy)) copy();  // unpinned if the core cannot be pinned
    });
  }
  while (ready.load() < copies) std::this_thread::yield();
  go.store(true);
  for (auto& t : pool) t.join();
  double sum = 0;
  for (double w : work) sum += w;
  return sum;
}

// What the bench measured, round by round.
struct BenchResults {
  std::map<int, double> best, core_best, copies_best;       // best rate per thread count, core, copies
  std::map<int, std::vector<double>> round_rate, round_copies;  // per thread count, each round's rate
  std::map<int, std::uint64_t> hash;                        // final state's hash per thread count
  std::map<int, std::vector<Backend::PhaseTime>> profile;   // of each thread count's first round
  std::vector<int> cores;                                   // the cores measured one by one
  double round_trip_ticks = 0, round_trip_ns = 0;           // a cache line between the first two cores and back
  DiscState warm;  // the state every measurement starts from: kWarmup past the packing (also --lammps's)
};

// Each round's ratios a[k] / b[k], and their median.
void print_rounds(const std::string& what, const std::vector<double>& a, const std::vector<double>& b, bool percent) {
  if (a.size() != b.size() || a.empty()) return;
  auto text = [percent](double r) {
    char buf[32];
    std::snprintf(buf, sizeof buf, percent ? "%.0f%%" : "x%.2f", percent ? 100.0 * r : r);
    return std::string(buf);
  };
  std::vector<double> r;
  std::printf("%s:", what.c_str());
  for (std::size_t k = 0; k < a.size(); ++k) {
    r.push_back(a[k] / b[k]);
    std::printf(" %s", text(r.back()).c_str());
  }
  std::printf("  (median %s)\n", text(median(r)).c_str());
}

// The summary lines after the rounds; returns whether every thread count
// ended in the same bits.
bool print_summary(const BenchOptions& o, BenchResults& res) {
  const int t1 = o.threads.front();
  bool same = true;
  for (int t : o.threads) {
    same = same && res.hash[t] == res.hash[t1];
    std::printf("best: threads %d  %.3g particle-steps/s  (x%.2f of %d thread%s)\n", t, res.best[t],
                res.best[t] / res.best[t1], t1, t1 == 1 ? "" : "s");
  }
  if (!res.core_best.empty()) {
    // Ratios are to the fastest single thread seen (pinned or not), so that
    // a round the scheduler put on the slower core cannot flatter them.
    double one = res.best.count(1) ? res.best[1] : 0.0;
    std::printf("cores:");
    for (const auto& [c, v] : res.core_best) {
      std::printf("  core %d %.3g", c, v);
      one = std::max(one, v);
    }
    std::printf(" particle-steps/s (one thread pinned to each)\n");
    for (int t : o.threads) {
      if (!res.copies_best.count(t)) continue;
      std::printf("threads %d: x%.2f of the fastest single thread (%.3g); %d independent copies at once "
                  "do x%.2f, the most this machine allows; %.0f%% of that reached\n",
                  t, res.best[t] / one, one, t, res.copies_best[t] / one, 100.0 * res.best[t] / res.copies_best[t]);
    }
  }
  for (int t : o.threads) {
    if (t == t1) continue;
    const std::string name = "threads " + std::to_string(t);
    print_rounds(name + " against threads " + std::to_string(t1) + " of the same round", res.round_rate[t],
                 res.round_rate[t1], false);
    if (res.round_copies.count(t))
      print_rounds(name + " against " + std::to_string(t) + " copies at once of the same round", res.round_rate[t],
                   res.round_copies[t], true);
  }
  for (const auto& [t, phases] : res.profile) {
    if (phases.empty()) continue;
    double all = 0;
    for (const auto& p : phases) all += p.ticks_per_step;
    std::printf("profile, threads %d (first round; ticks per step, per thread):", t);
    for (const auto& p : phases) {
      std::printf("  %s %.0f (%.0f%%", p.phase.c_str(), p.ticks_per_step, 100.0 * p.ticks_per_step / all);
      if (p.p99 > 0) std::printf("; a step's: median %.0f, 90%% %.0f, 99%% %.0f", p.median, p.p90, p.p99);
      std::printf(")");
    }
    std::printf("\n");
  }
  return same;
}

// The file of --json, before any work: refused if it cannot be written.
void check_json_file(const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path p(file);
  if (fs::is_directory(p)) throw ScenarioError("--json " + file + ": is a folder; name a file");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw ScenarioError("--json " + file + ": the folder " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0) throw ScenarioError("--json " + file + ": the folder " + dir.string() + " is not writable");
}

// The thread comparison, round by round, into `res`; returns the steps per measurement.
std::uint64_t thread_rounds(const BenchOptions& o, const Scenario& s, const DiscState& init, BenchResults& res) {
  using clock = std::chrono::steady_clock;
  const double n = double(init.size());
  // Warm up past the first contacts: the mixture at rest has none.
  {
    Simulation sim = bench_simulation(s, init, 1);
    run_to(sim, sim.steps(bench_detail::kWarmup));
    res.warm = sim.state();
  }
  const DiscState& warm = res.warm;
  // Calibrate the number of steps from a short single-thread run.
  std::uint64_t steps;
  {
    Simulation sim = bench_simulation(s, warm, 1);
    const auto t0 = clock::now();
    run_to(sim, 2000);
    const double w = std::chrono::duration<double>(clock::now() - t0).count();
    steps = std::max<std::uint64_t>(2000, std::uint64_t(2000 * o.seconds / w));
  }
  std::printf("bench: %s, backend %s, %zu discs, dt = %g s, %llu steps per measurement\n", s.source.c_str(),
              s.backend.c_str(), init.size(), s.backend_dt(), static_cast<unsigned long long>(steps));
  // One measurement: particle-steps per second and the final state's hash.
  auto measure = [&](int threads, double& rate, std::uint64_t& h) {
    Simulation sim = bench_simulation(s, warm, threads);
    const auto t0 = clock::now();
    run_to(sim, steps);
    const double w = std::chrono::duration<double>(clock::now() - t0).count();
    h = state_hash(sim.state());
    rate = double(steps) * n / w;
    if (!res.profile.count(threads)) res.profile[threads] = sim.backend().profile();
    return w;
  };
  const int tmax = *std::max_element(o.threads.begin(), o.threads.end());
  const std::vector<int> cores = o.per_core && tmax > 1 ? allowed_cores() : std::vector<int>{};
  res.cores = cores;
  // Round by round (a round takes seconds; the machine's speed changes from
  // minute to minute, so ratios within a round are steadier than ratios of bests).
  for (int r = 0; r < o.rounds; ++r) {
    for (int t : o.threads) {
      double rate;
      const double w = measure(t, rate, res.hash[t]);
      res.best[t] = std::max(res.best[t], rate);
      res.round_rate[t].push_back(rate);
      std::printf("  round %d  threads %d  %.3g particle-steps/s  %.2f s wall per simulated s  hash %016llx\n",
                  r + 1, t, rate, w / (double(steps) * s.backend_dt()), static_cast<unsigned long long>(res.hash[t]));
    }
    for (int c : cores) {
      double rate = 0;
      std::uint64_t h = 0;
      if (!on_core(c, [&] { measure(1, rate, h); })) continue;
      res.core_best[c] = std::max(res.core_best[c], rate);
      std::printf("  round %d  1 thread on core %d  %.3g particle-steps/s\n", r + 1, c, rate);
    }
    for (int t : o.threads) {
      if (t < 2 || std::size_t(t) > cores.size()) continue;
      const std::uint64_t block = std::max<std::uint64_t>(200, steps / 100);
      // A copy the guard stops does no more work; the first stop ends the bench after the round.
      std::mutex stop_mutex;
      std::optional<Outcome> stop;
      const double rate = copies_at_once(cores, t, o.seconds, [&] {
        auto sim = std::make_shared<Simulation>(bench_simulation(s, warm, 1));
        auto stopped = std::make_shared<bool>(false);
        return std::function<std::uint64_t()>([sim, stopped, block, n, &stop_mutex, &stop]() -> std::uint64_t {
          if (*stopped) return 0;
          const Outcome r = sim->run_until(sim->step() + block);
          if (r.ok()) return std::uint64_t(double(block) * n);
          *stopped = true;
          const std::lock_guard<std::mutex> lock(stop_mutex);
          if (!stop) stop = r;
          return 0;
        });
      });
      if (stop) throw Stopped{*stop};
      res.copies_best[t] = std::max(res.copies_best[t], rate);
      res.round_copies[t].push_back(rate);
      std::printf("  round %d  %d independent single-thread copies at once, one per core  %.3g particle-steps/s in all\n",
                  r + 1, t, rate);
    }
  }
  return steps;
}

// Every figure of the thread comparison as JSON.
nlohmann::ordered_json threads_json(const Scenario& s, std::size_t n, std::uint64_t steps, BenchResults& res,
                                    bool same) {
  using J = nlohmann::ordered_json;
  J j;
  j["scenario"] = s.source;
  j["backend"] = s.backend;
  j["discs"] = n;
  j["dt"] = s.backend_dt();
  j["steps_per_measurement"] = steps;
  j["bit_identical"] = same;
  j["threads"] = J::array();
  for (const auto& [t, rates] : res.round_rate) {
    char hash[20];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(res.hash[t]));
    J e = {{"threads", t}, {"round_rates", rates}, {"best_rate", res.best[t]}, {"hash", hash}};
    if (res.round_copies.count(t)) {
      std::vector<double> share;
      for (std::size_t k = 0; k < rates.size() && k < res.round_copies[t].size(); ++k)
        share.push_back(rates[k] / res.round_copies[t][k]);
      e["copies_round_rates"] = res.round_copies[t];
      e["copies_best_rate"] = res.copies_best[t];
      e["share_of_copies_rounds"] = share;
      e["share_of_copies_median"] = median(share);
    }
    J phases = J::array();
    for (const auto& p : res.profile[t])
      phases.push_back({{"phase", p.phase}, {"ticks_per_step", p.ticks_per_step}, {"median", p.median},
                        {"p90", p.p90}, {"p99", p.p99}});
    e["profile"] = phases;
    j["threads"].push_back(e);
  }
  j["cores"] = J::array();
  for (const auto& [c, v] : res.core_best) j["cores"].push_back({{"core", c}, {"best_rate", v}});
  if (res.round_trip_ticks > 0)
    j["core_round_trip"] = {{"cores", {res.cores[0], res.cores[1]}}, {"ticks", res.round_trip_ticks},
                            {"ns", res.round_trip_ns}};
  return j;
}

}  // namespace

int bench_command(const BenchOptions& o) {
  Scenario s, glue;
  std::vector<Scenario> sizes;
  std::string lmp;  // --lammps: the binary
  DiscState init;
  try {
    // Every part's input is checked before any work starts.
    s = load_scenario(o.scenario, o.overrides);
    if (!o.json.empty()) check_json_file(o.json);
    if (o.box2d_glue) glue = bench_detail::glue_scenario(o);
    if (!o.scale.empty()) sizes = bench_detail::scale_scenarios(o);
    if (o.lammps) {
      lmp = accuracy::find_lammps();
      if (lmp.empty())
        throw ScenarioError("--lammps: no LAMMPS binary: `lmp` is not on PATH and TRAYSEG_LMP is not set "
                            "(Debian: apt-get install lammps)");
      if (s.backend != "reference")
        throw ScenarioError("--lammps: the scenario's run.backend is \"" + s.backend +
                            "\"; LAMMPS is compared with the reference backend");
    }
    init = build_initial_state(s);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    BenchResults res;
    const std::uint64_t steps = thread_rounds(o, s, init, res);
    const bool same = print_summary(o, res);
    if (res.cores.size() >= 2) {
      const auto [ticks, ns] = core_round_trip(res.cores[0], res.cores[1]);
      res.round_trip_ticks = ticks;
      res.round_trip_ns = ns;
      if (ticks > 0)
        std::printf("one cache line from core %d to core %d and back: %.0f ticks (%.0f ns)\n", res.cores[0],
                    res.cores[1], ticks, ns);
    }
    std::printf("final states %s across thread counts\n", same ? "bit-identical" : "DIFFER");
    std::fflush(stdout);
    nlohmann::ordered_json report;
    report["versions"] = versions_json();
    report["bench"] = threads_json(s, init.size(), steps, res, same);
    if (o.box2d_glue) report["box2d_glue"] = bench_detail::bench_glue(o, glue);
    std::fflush(stdout);
    if (!sizes.empty()) report["scale"] = bench_detail::bench_scale(o, sizes);
    std::fflush(stdout);
    if (!lmp.empty()) report["lammps"] = bench_detail::bench_lammps(o, s, res.warm, lmp);
    if (!o.json.empty()) write_json_atomically(o.json, report);
    return same ? 0 : 1;
  } catch (const Stopped& e) {
    std::fflush(stdout);
    std::cerr << "error: " << e.outcome.message << "\n";
    return e.outcome.exit_code();
  } catch (const std::runtime_error& e) {  // the JSON file could not be written
    std::fflush(stdout);
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace trayseg
