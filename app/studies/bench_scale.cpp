// `trayseg bench --scale F1,F2,...` (bench_parts.hpp): the tray's Lx and Ly
// times sqrt(F) at the same area fractions (F times the discs), on one
// thread. For each size: particle-steps per second, the cost per
// particle-step relative to the smallest size (each round's ratio, sizes
// measured one after another in every round), the memory per disc and the
// packing time. Memory is read from /proc/self/status: the peak (VmHWM)
// over the size's packing, backend and warm-up, less the resident memory
// (VmRSS) just before, with the peak reset first (writing 5 to
// /proc/self/clear_refs) and freed heap handed back (malloc_trim); the
// smaller sizes stay resident meanwhile, so the growth is the new size's own.
#include "app/studies/bench_parts.hpp"

#include "app/setup/initial_state.hpp"
#include "app/setup/resources.hpp"
#include "physics/analysis/analysis.hpp"
#include "physics/reference/reference_backend.hpp"

#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

namespace trayseg::bench_detail {
namespace {

constexpr double kTargetDiscs = 1e6;  // the largest size (discs): extrapolated to if not measured
constexpr double kTargetReached = 0.95;  // a largest size of at least this share of kTargetDiscs stands for it (1)

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Resident memory now and its peak (bytes), from one read of
// /proc/self/status (so peak >= now); nullopt if unreadable.
struct Memory {
  std::optional<double> rss, hwm;
};
Memory memory_now() {
  std::ifstream in("/proc/self/status");
  std::string line;
  Memory m;
  while (std::getline(in, line)) {
    std::optional<double>* field = line.rfind("VmRSS:", 0) == 0 ? &m.rss : line.rfind("VmHWM:", 0) == 0 ? &m.hwm : nullptr;
    if (!field) continue;
    std::istringstream is(line.substr(6));
    double kb = 0;
    if (is >> kb) *field = kb * 1024.0;
  }
  return m;
}

// Resets VmHWM to the current resident memory; false if the kernel refuses.
bool reset_peak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return bool(out);
}

// CPU time of the calling thread (s): on this shared host a thread is often
// off its core, and the wall time then counts the others' work.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Least-squares slope of log(y) against log(x).
double log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += std::log(x[i]) / double(n);
    my += std::log(y[i]) / double(n);
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxx > 0 ? sxy / sxx : 0.0;
}

// One size of the tray and what was measured on it.
struct Size {
  Scenario s;
  double factor = 1;
  std::size_t n = 0;
  double pack_seconds = 0, pack_cpu_seconds = 0, warm_seconds = 0;  // wall, the thread's CPU (s)
  std::optional<double> peak_bytes, resident_bytes;  // growth over the scene (bytes)
  std::optional<Simulation> sim;
  std::vector<std::uint8_t> start;                   // the backend's state at the warm-up's end: each window's start
  std::uint64_t warm_steps = 0;                      // (steps)
  std::uint64_t steps = 0;                           // what --seconds of wall time would cover (steps)
  std::uint64_t window = 0;                          // steps per window, the same for every size (steps)
  std::uint64_t repeats = 1;                         // windows per round (1)
  std::vector<Backend::PhaseTime> warm_profile;       // cumulative at the warm-up's end
  SweepCounts warm_sweeps;                           // the reference's sweeps at the warm-up's end (sweeps)
  std::vector<double> rates, cpu_rates;               // each round's, per wall and per CPU second (particle-steps/s)
};

// Packs the size, makes its backend and warms it up; memory and times into `z`.
void set_up(const BenchOptions& o, Size& z) {
  using clock = std::chrono::steady_clock;
  malloc_trim(0);
  const bool reset = reset_peak();
  const std::optional<double> before = memory_now().rss;
  {
    const auto t0 = clock::now();
    const double c0 = thread_cpu_seconds();
    const DiscState init = build_initial_state(z.s);
    z.pack_cpu_seconds = thread_cpu_seconds() - c0;
    z.pack_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    z.n = init.size();
    z.sim.emplace(bench_simulation(z.s, init, 1));
  }
  const auto t0 = clock::now();
  z.warm_steps = z.sim->steps(o.scale_warmup);
  run_to(*z.sim, z.warm_steps);
  z.warm_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  z.warm_profile = z.sim->backend().profile();
  z.warm_sweeps = sweep_counts(z.sim->backend());
  const Memory after = memory_now();
  z.start = z.sim->backend().save();  // after the reading: the bench's own copy is not the simulation's memory
  if (reset && before && after.hwm) z.peak_bytes = *after.hwm - *before;
  if (before && after.rss) z.resident_bytes = *after.rss - *before;
  // The steps --seconds of wall time covers, from the warm-up's speed (a
  // short run if there was none); bench_scale makes the window from them.
  double per_step = z.warm_steps ? z.warm_seconds / double(z.warm_steps) : 0.0;
  if (per_step <= 0) {
    const auto t1 = clock::now();
    run_to(*z.sim, z.sim->step() + 20);
    per_step = std::chrono::duration<double>(clock::now() - t1).count() / 20;
  }
  z.steps = std::max<std::uint64_t>(20, std::uint64_t(o.seconds / std::max(per_step, 1e-12)));
}

// The phase ticks per disc and step over the measured rounds only: the
// profile is cumulative since the backend was made.
nlohmann::ordered_json round_profile(const Size& z) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  const std::vector<Backend::PhaseTime> end = z.sim->backend().profile();
  const double measured = double(z.window) * double(z.repeats) * double(z.rates.size());  // (steps)
  const double s0 = double(z.warm_steps), s1 = s0 + measured;
  if (end.size() != z.warm_profile.size() || s1 <= s0) return out;
  for (std::size_t k = 0; k < end.size(); ++k) {
    const double ticks = (end[k].ticks_per_step * s1 - z.warm_profile[k].ticks_per_step * s0) / (s1 - s0);
    out.push_back({{"phase", end[k].phase}, {"ticks_per_disc_step", ticks / double(z.n)}});
  }
  return out;
}

nlohmann::ordered_json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json();
}

// Each round's ratio of the smallest size's rate to this one's (its cost
// per particle-step relative to the smallest), and their median.
std::vector<double> relative(const std::vector<double>& rates0, const std::vector<double>& rates) {
  std::vector<double> rel;
  for (std::size_t r = 0; r < rates.size(); ++r) rel.push_back(rates0[r] / rates[r]);
  return rel;
}

// One size's line of the summary, and its JSON entry.
nlohmann::ordered_json size_json(const Size& z, const Size& z0) {
  const std::vector<double> rel = relative(z0.rates, z.rates), rel_cpu = relative(z0.cpu_rates, z.cpu_rates);
  const double best = *std::max_element(z.rates.begin(), z.rates.end());
  const double best0 = *std::max_element(z0.rates.begin(), z0.rates.end());
  // Sweeps in the measured windows (reference_sweep.cpp), and those done
  // again step by step for a list rebuild: their steps are done twice.
  const SweepCounts end = sweep_counts(z.sim->backend());
  const std::uint64_t sweeps = end.sweeps - z.warm_sweeps.sweeps, redone = end.replays - z.warm_sweeps.replays;
  char swept[96] = "";
  if (sweeps + redone > 0)
    std::snprintf(swept, sizeof swept, "  %llu sweeps, %llu more redone step by step",
                  static_cast<unsigned long long>(sweeps), static_cast<unsigned long long>(redone));
  std::printf("  %8zu discs  best %.3g particle-steps/s  cost x%.3f (per CPU s x%.3f; bests x%.3f)  "
              "%.0f B per disc peak, %.0f resident  packed in %.3g s (CPU %.3g s)%s\n",
              z.n, best, median(rel), median(rel_cpu), best0 / best, z.peak_bytes.value_or(0) / double(z.n),
              z.resident_bytes.value_or(0) / double(z.n), z.pack_seconds, z.pack_cpu_seconds, swept);
  nlohmann::ordered_json e;
  e["factor"] = z.factor;
  e["Lx"] = z.s.Lx;
  e["Ly"] = z.s.Ly;
  e["discs"] = z.n;
  e["pack_seconds"] = z.pack_seconds;
  e["pack_cpu_seconds"] = z.pack_cpu_seconds;
  e["warmup_wall_seconds"] = z.warm_seconds;
  e["window_steps"] = z.window;
  e["windows_per_round"] = z.repeats;
  e["round_rates"] = z.rates;
  e["round_cpu_rates"] = z.cpu_rates;
  e["best_rate"] = best;
  e["cost_relative_rounds"] = rel;
  e["cost_relative"] = median(rel);
  e["cost_relative_cpu_rounds"] = rel_cpu;
  e["cost_relative_cpu"] = median(rel_cpu);
  e["cost_relative_of_bests"] = best0 / best;
  e["peak_bytes"] = optional_json(z.peak_bytes);
  e["peak_bytes_per_disc"] = z.peak_bytes ? nlohmann::ordered_json(*z.peak_bytes / double(z.n)) : nullptr;
  e["resident_bytes"] = optional_json(z.resident_bytes);
  e["resident_bytes_per_disc"] = z.resident_bytes ? nlohmann::ordered_json(*z.resident_bytes / double(z.n)) : nullptr;
  e["profile"] = round_profile(z);
  e["sweeps"] = sweeps;
  e["sweeps_redone"] = redone;
  return e;
}

// Log-log exponents against the disc count, over all sizes and between the
// two largest (the local one the extrapolation uses: packing grows faster
// on larger trays), the extrapolation to kTargetDiscs if the largest size
// is below kTargetReached of it (--scale 1007 packs 999,451 discs), and
// the worst deviation from the smallest size's cost. Into `j`, and printed.
void fits(const std::vector<Size>& sizes, nlohmann::ordered_json& j) {
  std::vector<double> discs, cost, cost_cpu, pack;
  for (const nlohmann::ordered_json& e : j["sizes"]) {
    discs.push_back(e["discs"].get<double>());
    cost.push_back(e["cost_relative"].get<double>());
    cost_cpu.push_back(e["cost_relative_cpu"].get<double>());
    pack.push_back(std::max(e["pack_cpu_seconds"].get<double>(), 1e-9));
  }
  auto last_two = [](const std::vector<double>& v) { return std::vector<double>(v.end() - 2, v.end()); };
  const double ce = log_slope(discs, cost), ce2 = log_slope(last_two(discs), last_two(cost));
  const double cc = log_slope(discs, cost_cpu), cc2 = log_slope(last_two(discs), last_two(cost_cpu));
  const double pe = log_slope(discs, pack), pe2 = log_slope(last_two(discs), last_two(pack));
  j["cost_exponent"] = ce;
  j["cost_exponent_largest_two"] = ce2;
  j["cost_cpu_exponent"] = cc;
  j["cost_cpu_exponent_largest_two"] = cc2;
  j["pack_cpu_exponent"] = pe;
  j["pack_cpu_exponent_largest_two"] = pe2;
  std::printf("  exponents (log-log slopes against discs; all sizes / the two largest): cost per particle-step "
              "%.3f / %.3f (per CPU s %.3f / %.3f), packing CPU time %.3f / %.3f\n",
              ce, ce2, cc, cc2, pe, pe2);
  const std::size_t m = discs.size();
  if (discs[m - 1] < kTargetReached * kTargetDiscs) {
    const double ratio = kTargetDiscs / discs[m - 1];
    const double pack_x = pack[m - 1] * std::pow(ratio, pe2), cost_x = cost[m - 1] * std::pow(ratio, ce2);
    j["extrapolated"] = {{"discs", kTargetDiscs},
                         {"from", "the largest size measured, with the exponents between the two largest"},
                         {"pack_cpu_seconds", pack_x},
                         {"cost_relative", cost_x}};
    std::printf("  extrapolated to %.0f discs (not measured: from %zu discs with the two largest sizes' "
                "exponents): packing %.3g CPU s, cost x%.3f\n",
                kTargetDiscs, sizes.back().n, pack_x, cost_x);
  }
  double worst = 0;
  for (double c : cost) worst = std::max(worst, std::abs(c - 1));
  j["cost_worst_deviation"] = worst;
  std::printf("  cost per particle-step within %.0f%% of the smallest size's over the sizes measured "
              "(target: flat within +-20%% from 1e3 to 1e6 discs)\n",
              100 * worst);
}

}  // namespace

std::vector<Scenario> scale_scenarios(const BenchOptions& o) {
  std::vector<double> f = o.scale;
  std::sort(f.begin(), f.end());
  if (std::adjacent_find(f.begin(), f.end()) != f.end())
    throw ScenarioError("--scale: the factor " + num(*std::adjacent_find(f.begin(), f.end())) +
                        " is given twice; give each size once");
  const Scenario base = load_scenario(o.scenario, o.overrides);
  if (base.init_kind == "file")
    throw ScenarioError(base.where() + ": key 'init.kind' = \"file\": --scale packs each tray anew; "
                        "use \"mixed\" or \"layers\"");
  for (const SpeciesSpec* sp : {&base.big, &base.small})
    if (sp->count)
      throw ScenarioError(base.where() + ": key 'species." + std::string(sp == &base.big ? "big" : "small") +
                          ".count' fixes the number of discs; --scale keeps the area fractions "
                          "(give species.*.area_fraction instead)");
  std::vector<Scenario> out;
  double bytes = 0, available = 0;
  for (double k : f) {
    std::vector<std::string> ov = o.overrides;
    ov.push_back("tray.Lx=" + num(base.Lx * std::sqrt(k)));
    ov.push_back("tray.Ly=" + num(base.Ly * std::sqrt(k)));
    try {
      out.push_back(load_scenario(o.scenario, ov));
      ResourceOptions ro;
      ro.threads = 1;
      ro.runs = false;
      std::vector<std::string> notes;
      const ResourceEstimate e = check_resources(out.back(), ro, &notes);
      for (const std::string& n : notes) std::cerr << "note: --scale " << num(k) << ": " << n << "\n";
      bytes += e.bytes;
      available = e.available;
    } catch (const ScenarioError& e) {
      throw ScenarioError("--scale " + num(k) + ": " + e.what());
    }
  }
  // Every size stays resident until the end (the rounds alternate them).
  if (available > 0 && bytes > 0.8 * available)
    throw ScenarioError("--scale: the sizes together need about " + bytes_text(bytes) + ", more than 80% of the " +
                        bytes_text(available) + " this machine has free; measure fewer or smaller sizes");
  return out;
}

nlohmann::ordered_json bench_scale(const BenchOptions& o, const std::vector<Scenario>& scenarios) {
  using clock = std::chrono::steady_clock;
  std::vector<double> f = o.scale;
  std::sort(f.begin(), f.end());
  std::vector<Size> sizes(scenarios.size());
  std::printf("scale: the tray's Lx and Ly times sqrt(F) at the same area fractions, backend %s, 1 thread, "
              "dt = %g s, %g s warm-up\n",
              scenarios.front().backend.c_str(), scenarios.front().backend_dt(), o.scale_warmup);
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    Size& z = sizes[k];
    z.s = scenarios[k];
    z.factor = f[k];
    set_up(o, z);
    std::printf("  F %g: tray %.4g x %.4g cm, %zu discs, packed in %.3g s; peak memory +%.3g MB (%.0f B per disc), "
                "resident +%.3g MB; warm-up %.3g s wall, %llu steps in --seconds\n",
                z.factor, z.s.Lx, z.s.Ly, z.n, z.pack_seconds, z.peak_bytes.value_or(0) / 1e6,
                z.peak_bytes.value_or(0) / double(z.n), z.resident_bytes.value_or(0) / 1e6, z.warm_seconds,
                static_cast<unsigned long long>(z.steps));
    std::fflush(stdout);
  }
  // Every size is measured on the same window of simulated time: `window`
  // steps from the end of its warm-up, its state restored before each
  // window. The cost of a step depends on the state (just after the
  // packing a disc has about five times the contacts it has 0.2 s later:
  // docs/speed.md), so sizes measured over different stretches of time
  // would differ by their physics, not by their size. The window is what
  // --seconds covers on the largest size; a smaller size repeats it about
  // as often as its steps are cheaper, so every size gets about --seconds.
  std::uint64_t window = sizes.front().steps;
  for (const Size& z : sizes) window = std::min(window, z.steps);
  for (Size& z : sizes) {
    z.window = window;
    z.repeats = std::max<std::uint64_t>(1, z.steps / window);
  }
  std::printf("  each size measured on the same %llu steps (%.3g s of simulated time) after its warm-up, "
              "restored before each window; windows per round:",
              static_cast<unsigned long long>(window), double(window) * scenarios.front().backend_dt());
  for (const Size& z : sizes) std::printf(" %llu", static_cast<unsigned long long>(z.repeats));
  std::printf("\n");
  for (int r = 0; r < o.rounds; ++r) {
    for (Size& z : sizes) {
      double w = 0, c = 0;
      for (std::uint64_t k = 0; k < z.repeats; ++k) {
        z.sim->backend().restore(z.start);
        const std::uint64_t from = z.sim->step();
        const auto t0 = clock::now();
        const double c0 = thread_cpu_seconds();
        run_to(*z.sim, from + window);
        c += thread_cpu_seconds() - c0;
        w += std::chrono::duration<double>(clock::now() - t0).count();
      }
      const double work = double(window) * double(z.repeats) * double(z.n);
      z.rates.push_back(work / w);
      z.cpu_rates.push_back(work / c);
    }
    std::printf("  round %d:", r + 1);
    for (const Size& z : sizes) std::printf("  %zu discs %.3g (per CPU s %.3g)", z.n, z.rates.back(), z.cpu_rates.back());
    std::printf(" particle-steps/s\n");
    std::fflush(stdout);
  }
  // The summary: each size against the smallest, round by round.
  nlohmann::ordered_json j;
  j["backend"] = scenarios.front().backend;
  j["threads"] = 1;
  j["dt"] = scenarios.front().backend_dt();
  j["warmup_seconds"] = o.scale_warmup;
  j["memory_source"] =
      "peak_bytes: VmHWM after the size's packing, backend and warm-up minus VmRSS before them "
      "(/proc/self/status; VmHWM reset by writing 5 to /proc/self/clear_refs, after malloc_trim(0)); "
      "resident_bytes: VmRSS after minus before";
  j["cpu_source"] = "CLOCK_THREAD_CPUTIME_ID of the thread that packs and steps (one thread)";
  j["sizes"] = nlohmann::ordered_json::array();
  std::printf("scale summary (cost per particle-step relative to %zu discs: the median of each round's ratio, "
              "per wall and per CPU second):\n",
              sizes.front().n);
  for (const Size& z : sizes) j["sizes"].push_back(size_json(z, sizes.front()));
  if (sizes.size() >= 2) fits(sizes, j);
  return j;
}

}  // namespace trayseg::bench_detail
