#include "app/studies/accuracy.hpp"
#include "app/studies/accuracy_internal.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "app/studies/lammps_peer.hpp"
#include "app/util/parallel.hpp"
#include "physics/model/contact_law.hpp"
#include "physics/reference/reference_backend.hpp"
#include "render/plot.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>

namespace trayseg::accuracy {

namespace fs = std::filesystem;
using namespace detail;

// ---- the command ---------------------------------------------------------------

namespace {

struct Job {
  std::function<void()> run;
  std::string what;
};

// Runs the jobs on `threads` workers; each job writes only its own slot.
void run_jobs(std::vector<Job>& jobs, int threads, bool progress) {
  parallel_for(jobs.size(), threads, [&](std::size_t i) { jobs[i].run(); },
               [&](std::size_t i, std::size_t n) {
                 if (progress) std::fprintf(stderr, "  [%zu/%zu] %s\n", n, jobs.size(), jobs[i].what.c_str());
               });
}

}  // namespace

int accuracy_command(const AccuracyOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  auto bad = [](const std::string& msg) {
    std::cerr << "error: " << msg << "\n";
    return kExitBadInput;
  };
  // Input checks before any work.
  const fs::path out = o.out.empty() ? fs::path("runs/accuracy") : fs::path(o.out);
  Scenario scene;
  try {
    scene = load_for_output(o.scenario, o.overrides, out, o.force);
  } catch (const ScenarioError& e) {
    return bad(e.what());
  }
  const Model scene_model = scene.model();
  if (o.reference_dt.empty()) return bad("--reference-dt: give at least one time step (s)");
  const double limit = contact_limits(scene_model).stability_limit;
  for (double dt : o.reference_dt)
    if (!(dt > 0) || dt > limit)
      return bad("--reference-dt " + fmt(dt, "%g") + ": allowed 0 < dt <= " + fmt(limit, "%.3g") +
                 " s (the reference's stability limit for the stiffest contact)");
  for (double dt : o.lammps_dt)
    if (!(dt > 0) || dt > limit)
      return bad("--lammps-dt " + fmt(dt, "%g") + ": allowed 0 < dt <= " + fmt(limit, "%.3g") +
                 " s (the deck integrates the same springs as the reference)");
  for (double dt : o.box2d_dt)
    if (!(dt > 0) || dt > 0.05) return bad("--box2d-dt " + fmt(dt, "%g") + ": allowed 0 < dt <= 0.05 s");
  for (int it : o.box2d_iterations)
    if (it < 1 || it > 100) return bad("--box2d-iterations " + std::to_string(it) + ": allowed 1..100");
  for (int su : o.box2d_substeps)
    if (su < 1 || su > 64) return bad("--box2d-substeps " + std::to_string(su) + ": allowed 1..64");
  if (!(o.cost_seconds > 0)) return bad("--cost-seconds " + fmt(o.cost_seconds, "%g") + ": must be > 0 (s)");
  if (o.stat.seeds < 1) return bad("--seeds " + std::to_string(o.stat.seeds) + ": at least 1");
  if (!(o.stat.equilibrate >= 0) || !(o.stat.duration > o.stat.equilibrate))
    return bad("--duration " + fmt(o.stat.duration, "%g") + " / --equilibrate " + fmt(o.stat.equilibrate, "%g") +
               ": need 0 <= equilibrate < duration (s)");
  if (!(o.stat.sample_interval > 0) || o.stat.sample_interval > o.stat.duration - o.stat.equilibrate)
    return bad("--sample-interval " + fmt(o.stat.sample_interval, "%g") + ": need 0 < interval <= duration - equilibrate (s)");
  if (o.jobs < 1) return bad("--jobs " + std::to_string(o.jobs) + ": at least 1");
  const SegregationStage& sg = o.segregation;
  if (!sg.settings.empty()) {
    if (sg.seeds < 1) return bad("--segregation-seeds " + std::to_string(sg.seeds) + ": at least 1");
    if (sg.first_seed < 0) return bad("--segregation-first-seed " + std::to_string(sg.first_seed) + ": at least 0");
    if (!(sg.duration > 0)) return bad("--segregation-time " + fmt(sg.duration, "%g") + ": must be > 0 (s)");
  }

  std::vector<Setting> settings;
  std::vector<double> ref_dt = o.reference_dt;
  std::sort(ref_dt.begin(), ref_dt.end());
  for (double dt : ref_dt) settings.push_back({"reference", dt, 0, 0});
  for (double dt : o.box2d_dt)
    for (int it : o.box2d_iterations)
      for (int su : o.box2d_substeps) settings.push_back({"box2d", dt, it, su});
  // LAMMPS rows: exported decks run by `lmp` (app/studies/lammps_peer.hpp).
  LammpsPeer peer{o.lammps ? find_lammps() : std::string(), out / "lammps"};
  std::string lammps_note;
  if (o.lammps && peer.lmp.empty()) {
    lammps_note = "LAMMPS not found (no `lmp` on PATH, TRAYSEG_LMP not set): no LAMMPS rows. "
                  "Install Debian's lammps package (.ci/setup does).";
    std::cerr << "warning: " << lammps_note << "\n";
  }
  if (!peer.lmp.empty())
    for (double dt : o.lammps_dt) settings.push_back({"lammps", dt, 0, 0});
  // The segregation settings: each one of the swept settings (its cost is measured there).
  std::vector<std::size_t> seg_rows;
  for (const std::string& spec : sg.settings) {
    Setting want;
    try {
      want = parse_setting(spec);
    } catch (const std::invalid_argument& e) {
      return bad(e.what());
    }
    const std::size_t found = std::size_t(std::find(settings.begin(), settings.end(), want) - settings.begin());
    if (found == settings.size())
      return bad("--segregation " + spec + ": not among the swept settings; add its dt to --" + want.backend +
                 "-dt" + (want.backend == "box2d" ? " (and its iterations and sub-steps to --box2d-iterations, --box2d-substeps)" : ""));
    if (std::find(seg_rows.begin(), seg_rows.end(), found) != seg_rows.end())
      return bad("--segregation " + spec + ": given twice");
    seg_rows.push_back(found);
  }
  auto folder = [](const Setting& st) {
    std::string n = st.label();
    for (char& c : n)
      if (c == ' ' || c == '=') c = '_';
    return n;
  };

  try {
    fs::create_directories(out);
    std::vector<Measurement> ms(settings.size());
    for (std::size_t i = 0; i < settings.size(); ++i) ms[i].setting = settings[i];

    // 1. Cost: one setting at a time, nothing else running in this process.
    DiscState init = build_initial_state(scene);
    DiscState warm;
    {
      Model m = scene_model;
      m.dt = 2.5e-5;  // s: past the first contacts quickly
      auto b = make_reference_backend(m, init, ReferenceOptions{});
      b->advance(std::uint64_t(0.2 / m.dt));
      b->read_state(warm);
    }
    if (o.progress) std::fprintf(stderr, "accuracy: cost of %zu settings, %g s each\n", settings.size(), o.cost_seconds);
    for (auto& m : ms) {
      if (m.setting.backend != "lammps") {
        m.cost = measure_cost(m.setting, scene_model, warm, o.cost_seconds);
      } else {
        try {
          m.cost = measure_lammps_cost(peer, m.setting.dt, scene, warm, o.cost_seconds, peer.work / folder(m.setting) / "cost");
        } catch (const std::exception& e) {  // the row stays, unmeasured and marked unstable
          m.cost.stable = false;
          std::fprintf(stderr, "note: %s: cost run failed: %s\n", m.setting.label().c_str(), e.what());
        }
      }
      if (o.progress)
        std::fprintf(stderr, "  %s: %.3g wall s per simulated s, %.3g particle-steps/s%s\n", m.setting.label().c_str(),
                     m.cost.wall_per_sim_s, m.cost.particle_steps_per_s, m.cost.stable ? "" : " (UNSTABLE)");
    }

    // 2. Deterministic and statistical measurements, `jobs` at a time.
    // Each seed's packed state of the scene, built once for both ensembles.
    std::map<std::uint64_t, DiscState> packed;
    auto add_seeds = [&](int first, int count) {
      for (int k = 0; k < count; ++k) {
        Scenario s = scene;
        s.seed = std::uint64_t(first + k);
        if (!packed.count(s.seed)) packed[s.seed] = build_initial_state(s);
      }
    };
    if (o.statistical) add_seeds(1, o.stat.seeds);
    if (!seg_rows.empty()) add_seeds(sg.first_seed, sg.seeds);
    std::vector<std::vector<StatRun>> stat_runs(settings.size(), std::vector<StatRun>(std::size_t(o.stat.seeds)));
    std::vector<Job> jobs;
    // Segregation: seed k's packed state and noise, at each chosen setting.
    std::vector<std::vector<SegregationRun>> seg_runs(seg_rows.size(), std::vector<SegregationRun>(std::size_t(sg.seeds)));
    for (std::size_t j = 0; j < seg_rows.size(); ++j)
      for (int k = 0; k < sg.seeds; ++k)
        jobs.push_back({[&, j, k]() {
                          Model m = scene_model;
                          m.seed = std::uint64_t(sg.first_seed + k);
                          seg_runs[j][std::size_t(k)] =
                              measure_segregation_run(settings[seg_rows[j]], m, packed.at(m.seed), sg.duration);
                        },
                        "segregation seed " + std::to_string(sg.first_seed + k) + " " + settings[seg_rows[j]].label()});
    if (!seg_rows.empty() && o.progress) {
      double cpu = 0;
      for (std::size_t i : seg_rows) cpu += ms[i].cost.wall_per_sim_s * sg.duration * sg.seeds;
      std::fprintf(stderr, "accuracy: segregation stage, %zu settings x %d seeds x %g s: about %.2g CPU hours\n",
                   seg_rows.size(), sg.seeds, sg.duration, cpu / 3600);
    }
    for (std::size_t i = 0; i < settings.size(); ++i) {
      const bool lmp = settings[i].backend == "lammps";
      const fs::path dir = peer.work / folder(settings[i]);
      jobs.push_back({[&ms, &peer, i, lmp, dir]() {
                        if (!lmp) {
                          ms[i].det = measure_deterministic(ms[i].setting);
                          return;
                        }
                        try {  // a failed deck leaves the row's deterministic errors unmeasured
                          ms[i].det = measure_lammps_deterministic(peer, ms[i].setting.dt, dir / "deterministic");
                        } catch (const std::exception& e) {
                          std::fprintf(stderr, "note: %s: deterministic decks failed: %s\n",
                                       ms[i].setting.label().c_str(), e.what());
                        }
                      },
                      "deterministic " + settings[i].label()});
      if (!o.statistical) continue;
      for (int k = 0; k < o.stat.seeds; ++k) {
        jobs.push_back({[&, i, k, lmp, dir]() {
                          const std::uint64_t seed = std::uint64_t(k + 1);
                          if (lmp) {
                            stat_runs[i][std::size_t(k)] = measure_lammps_stat_run(
                                peer, settings[i].dt, scene, packed.at(seed), seed, o.stat,
                                dir / ("seed" + std::to_string(seed)));
                            return;
                          }
                          Model m = scene_model;
                          m.seed = seed;
                          stat_runs[i][std::size_t(k)] = measure_stat_run(settings[i], m, packed.at(seed), o.stat);
                        },
                        "ensemble seed " + std::to_string(k + 1) + " " + settings[i].label()});
      }
    }
    // Longest first (segregation, then ensemble runs; within each, smallest dt,
    // then more sub-steps) so the pool ends together.
    auto rank = [](const Job& j) { return j.what.rfind("segregation", 0) == 0 ? 0 : j.what.rfind("ensemble", 0) == 0 ? 1 : 2; };
    std::stable_sort(jobs.begin(), jobs.end(), [&](const Job& a, const Job& b) { return rank(a) < rank(b); });
    if (o.progress) std::fprintf(stderr, "accuracy: %zu measurements on %d workers\n", jobs.size(), o.jobs);
    run_jobs(jobs, o.jobs, o.progress);
    for (std::size_t i = 0; i < settings.size(); ++i) {
      if (!o.statistical) continue;
      ms[i].stat = ensemble(stat_runs[i]);
      for (const auto& r : stat_runs[i])
        if (!r.ok) std::fprintf(stderr, "note: %s: a run failed: %s\n", settings[i].label().c_str(), r.failure.c_str());
    }

    for (std::size_t j = 0; j < seg_rows.size(); ++j) {
      ms[seg_rows[j]].seg = segregation_ensemble(seg_runs[j]);
      for (const auto& r : seg_runs[j])
        if (!r.ok) std::fprintf(stderr, "note: %s: a segregation run failed: %s\n", settings[seg_rows[j]].label().c_str(), r.failure.c_str());
    }

    // 3. Rows, Pareto fronts, files.
    std::vector<AccuracyRow> rows;
    const Measurement* seg_base = seg_rows.empty() ? nullptr : &ms[seg_rows.front()];
    for (const auto& m : ms) rows.push_back(make_row(m, ms.front(), seg_base));
    mark_pareto(rows);
    write_measurements(out / "measurements.csv", ms);
    write_csv(out / "speed_vs_error.csv", rows);
    if (!seg_rows.empty()) write_segregation_runs(out / "segregation.csv", settings, seg_rows, seg_runs, sg.first_seed);
    std::vector<Measurement> ref_ladder;
    std::vector<AccuracyRow> ref_rows;
    for (std::size_t i = 0; i < ms.size(); ++i)
      if (ms[i].setting.backend == "reference") { ref_ladder.push_back(ms[i]); ref_rows.push_back(rows[i]); }
    const auto tol = default_tolerances();
    write_pareto_dat(out / "speed_vs_error_pareto.dat", rows);
    const PlotResult plot = gnuplot_figure(out, "speed_vs_error", plot_script(rows));
    if (!plot.ok) std::cerr << "warning: speed_vs_error.png not drawn: " << plot.message << "\n";
    const double wall = std::chrono::duration<double>(clock::now() - t_start).count();
    const std::string md = markdown(rows, tol, o, convergence_section(ref_ladder, ref_rows),
                                    segregation_section(ms, rows, seg_rows, o), wall, lammps_note);
    std::ofstream(out / "speed_vs_error.md") << md;
    std::cout << md;
    std::cerr << "wrote " << out.string() << "/speed_vs_error.{csv,md,png,gp}, measurements.csv"
              << (seg_rows.empty() ? "" : ", segregation.csv") << " in " << fmt(wall, "%.0f")
              << " s\n";
  } catch (const ScenarioError& e) {
    return bad(e.what());
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace trayseg::accuracy
