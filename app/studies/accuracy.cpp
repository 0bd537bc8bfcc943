#include "app/studies/accuracy.hpp"
#include "app/studies/accuracy_internal.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/checkpoint.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/scenario.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"
#include "app/studies/lammps_peer.hpp"
#include "app/studies/study_sampler.hpp"
#include "app/util/parallel.hpp"
#include "physics/model/contact_law.hpp"
#include "render/plot.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

// The input checks before any work: the message of the first bad option, or "".
std::string check_options(const AccuracyOptions& o, const Model& scene_model) {
  if (o.reference_dt.empty()) return "--reference-dt: give at least one time step (s)";
  const double limit = contact_limits(scene_model).stability_limit;
  for (double dt : o.reference_dt)
    if (!(dt > 0) || dt > limit)
      return "--reference-dt " + fmt(dt, "%g") + ": allowed 0 < dt <= " + fmt(limit, "%.3g") +
             " s (the reference's stability limit for the stiffest contact)";
  for (double dt : o.lammps_dt)
    if (!(dt > 0) || dt > limit)
      return "--lammps-dt " + fmt(dt, "%g") + ": allowed 0 < dt <= " + fmt(limit, "%.3g") +
             " s (the deck integrates the same springs as the reference)";
  for (double dt : o.box2d_dt)
    if (!(dt > 0) || dt > 0.05) return "--box2d-dt " + fmt(dt, "%g") + ": allowed 0 < dt <= 0.05 s";
  for (int it : o.box2d_iterations)
    if (it < 1 || it > 100) return "--box2d-iterations " + std::to_string(it) + ": allowed 1..100";
  for (int su : o.box2d_substeps)
    if (su < 1 || su > 64) return "--box2d-substeps " + std::to_string(su) + ": allowed 1..64";
  if (!(o.cost_seconds > 0)) return "--cost-seconds " + fmt(o.cost_seconds, "%g") + ": must be > 0 (s)";
  if (o.stat.seeds < 1) return "--seeds " + std::to_string(o.stat.seeds) + ": at least 1";
  if (!(o.stat.equilibrate >= 0) || !(o.stat.duration > o.stat.equilibrate))
    return "--duration " + fmt(o.stat.duration, "%g") + " / --equilibrate " + fmt(o.stat.equilibrate, "%g") +
           ": need 0 <= equilibrate < duration (s)";
  if (!(o.stat.sample_interval > 0) || o.stat.sample_interval > o.stat.duration - o.stat.equilibrate)
    return "--sample-interval " + fmt(o.stat.sample_interval, "%g") + ": need 0 < interval <= duration - equilibrate (s)";
  if (o.jobs < 1) return "--jobs " + std::to_string(o.jobs) + ": at least 1";
  if (o.phases < 1 || o.phases > 10000) return "--phases " + std::to_string(o.phases) + ": allowed 1..10000";
  const SegregationStage& sg = o.segregation;
  if (!sg.settings.empty()) {
    if (sg.seeds < 1) return "--segregation-seeds " + std::to_string(sg.seeds) + ": at least 1";
    if (sg.first_seed < 0) return "--segregation-first-seed " + std::to_string(sg.first_seed) + ": at least 0";
    if (!(sg.duration > 0)) return "--segregation-time " + fmt(sg.duration, "%g") + ": must be > 0 (s)";
  }
  return "";
}

// Everything one accuracy run measures, filled stage by stage.
struct Study {
  Study(const AccuracyOptions& options, fs::path folder) : o(options), out(std::move(folder)) {}
  const AccuracyOptions& o;
  fs::path out;
  Scenario scene;
  Model scene_model;
  GuardLimits guard;                    // the scene's, as `trayseg run`'s
  LammpsPeer peer;
  std::string lammps_note;              // why there are no LAMMPS rows, if asked for and missing
  std::vector<Setting> settings;        // the rows, in order; the first is the converged reference
  std::vector<std::size_t> seg_rows;    // the rows of the --segregation settings, in their order
  std::vector<Measurement> ms;          // per row
  std::map<std::uint64_t, DiscState> packed;                 // each seed's packed state of the scene
  std::vector<std::vector<StatRun>> stat_runs;               // per row and seed
  std::vector<std::vector<SegregationRun>> seg_runs;         // per segregation setting and seed
  std::vector<std::vector<bool>> seg_reused;                 // per segregation setting and seed: from segregation_runs/
};

// The swept settings (reference ladder ascending, Box2D, LAMMPS if found)
// and the rows of the segregation settings. Returns the message of a bad
// --segregation setting, or "".
std::string make_settings(Study& st) {
  const AccuracyOptions& o = st.o;
  std::vector<double> ref_dt = o.reference_dt;
  std::sort(ref_dt.begin(), ref_dt.end());
  for (double dt : ref_dt) st.settings.push_back({"reference", dt, 0, 0});
  for (double dt : o.box2d_dt)
    for (int it : o.box2d_iterations)
      for (int su : o.box2d_substeps) st.settings.push_back({"box2d", dt, it, su});
  // LAMMPS rows: exported decks run by `lmp` (app/studies/lammps_peer.hpp).
  st.peer = LammpsPeer{o.lammps ? find_lammps() : std::string(), st.out / "lammps"};
  if (o.lammps && st.peer.lmp.empty()) {
    st.lammps_note = "LAMMPS not found (no `lmp` on PATH, TRAYSEG_LMP not set): no LAMMPS rows. "
                     "Install Debian's lammps package (.ci/setup does).";
    std::cerr << "warning: " << st.lammps_note << "\n";
  }
  if (!st.peer.lmp.empty())
    for (double dt : o.lammps_dt) st.settings.push_back({"lammps", dt, 0, 0});
  // The segregation settings: each one of the swept settings (its cost is measured there).
  for (const std::string& spec : o.segregation.settings) {
    Setting want;
    try {
      want = parse_setting(spec);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    const auto found = std::size_t(std::find(st.settings.begin(), st.settings.end(), want) - st.settings.begin());
    if (found == st.settings.size())
      return "--segregation " + spec + ": not among the swept settings; add its dt to --" + want.backend + "-dt" +
             (want.backend == "box2d" ? " (and its iterations and sub-steps to --box2d-iterations, --box2d-substeps)"
                                      : "");
    if (std::find(st.seg_rows.begin(), st.seg_rows.end(), found) != st.seg_rows.end())
      return "--segregation " + spec + ": given twice";
    st.seg_rows.push_back(found);
  }
  return "";
}

// The subfolder of a LAMMPS row's decks.
std::string folder(const Setting& st) {
  std::string n = st.label();
  for (char& c : n)
    if (c == ' ' || c == '=') c = '_';
  return n;
}

// A state of the scene past its first contacts, for the cost runs: 0.2 s of
// the reference at dt = 2.5e-5 s. Throws std::runtime_error with the
// driver's message if the guard stops it.
DiscState warm_state(const Study& st, const DiscState& init) {
  Model m = st.scene_model;
  m.dt = 2.5e-5;  // s: past the first contacts quickly
  Simulation sim(make_backend(BackendSpec{}, m, init), study_options(st.guard));
  const Outcome r = sim.run_for(0.2);
  if (!r.ok()) throw std::runtime_error(r.message);
  return sim.state();
}

// 1. Cost: one setting at a time, nothing else running in this process.
void measure_costs(Study& st) {
  const AccuracyOptions& o = st.o;
  const DiscState warm = warm_state(st, build_initial_state(st.scene));
  if (o.progress) std::fprintf(stderr, "accuracy: cost of %zu settings, %g s each\n", st.settings.size(), o.cost_seconds);
  for (auto& m : st.ms) {
    const std::string label = m.setting.label();
    if (m.setting.backend != "lammps") {
      m.cost = measure_cost(m.setting, st.scene_model, warm, o.cost_seconds, st.guard);
      if (!m.cost.stable) std::fprintf(stderr, "note: %s: cost run stopped: %s\n", label.c_str(), m.cost.failure.c_str());
    } else {
      try {
        m.cost = measure_lammps_cost(st.peer, m.setting.dt, st.scene, warm, o.cost_seconds,
                                     st.peer.work / folder(m.setting) / "cost");
      } catch (const std::exception& e) {  // the row stays, unmeasured and marked unstable
        m.cost.stable = false;
        m.cost.failure = e.what();
        std::fprintf(stderr, "note: %s: cost run failed: %s\n", label.c_str(), e.what());
      }
    }
    if (o.progress)
      std::fprintf(stderr, "  %s: %.3g wall s per simulated s, %.3g particle-steps/s%s\n", label.c_str(),
                   m.cost.wall_per_sim_s, m.cost.particle_steps_per_s, m.cost.stable ? "" : " (UNSTABLE)");
  }
}

// ---- a segregation stage that continues where it stopped ------------------
//
// Each finished segregation run is kept in segregation_runs/ of the output
// folder, one JSON file per setting and seed, and accuracy.json names the
// scene and the run length they belong to. The same command on the same
// folder (any --segregation settings and seeds) reuses every kept run of
// that scene and length and runs the others: a stage of hours can be
// stopped and continued. The rest of the report is measured again.

const char* const kIdentityFile = "accuracy.json";
const char* const kRunsFolder = "segregation_runs";

// What decides a segregation run besides its setting and seed: the
// scenario (path and text), its overrides and the run length.
nlohmann::ordered_json stage_identity(const AccuracyOptions& o) {
  nlohmann::ordered_json j = input_identity(o.scenario, o.overrides);
  j["segregation_time"] = o.segregation.duration;
  return j;
}

enum class FolderState { Empty, SameStage, Other };
// Whether `out` is empty (or missing), holds a segregation stage of the
// same identity, or holds something else.
FolderState folder_state(const fs::path& out, const nlohmann::ordered_json& identity) {
  if (!fs::exists(out) || (fs::is_directory(out) && fs::is_empty(out))) return FolderState::Empty;
  std::ifstream f(out / kIdentityFile);
  if (!f) return FolderState::Other;
  try {
    const nlohmann::json old = nlohmann::json::parse(f);
    return old.value("identity", nlohmann::json()) == nlohmann::json(identity) ? FolderState::SameStage : FolderState::Other;
  } catch (const nlohmann::json::exception&) {
    return FolderState::Other;
  }
}

fs::path run_file(const Study& st, const Setting& setting, int seed) {
  return st.out / kRunsFolder / (folder(setting) + "_seed" + std::to_string(seed) + ".json");
}

double json_num(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : kNaN; }

// The kept run of this setting and seed, if its file is whole and is that run's.
std::optional<SegregationRun> load_run(const fs::path& file, const Setting& setting, int seed, double duration) {
  std::ifstream f(file);
  if (!f) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    if (j.at("setting") != setting.label() || j.at("seed") != seed || j.at("segregation_time") != duration) {
      std::fprintf(stderr, "warning: %s is not the run of %s, seed %d: run again\n", file.string().c_str(),
                   setting.label().c_str(), seed);
      return std::nullopt;
    }
    SegregationRun r;
    r.ok = j.at("ok").get<bool>();
    r.failure = j.at("failure").get<std::string>();
    r.order = json_num(j.at("order"));
    r.order_cg = json_num(j.at("order_cg"));
    r.m_star = j.at("m_star").get<int>();
    r.stripes = j.at("stripe_count_rs").get<int>();
    r.wall_s = json_num(j.at("wall_s"));
    return r;
  } catch (const nlohmann::json::exception& e) {
    std::fprintf(stderr, "warning: %s cannot be read (%s): run again\n", file.string().c_str(), e.what());
    return std::nullopt;
  }
}

void keep_run(const fs::path& file, const Setting& setting, int seed, double duration, const SegregationRun& r) {
  nlohmann::ordered_json j;
  j["setting"] = setting.label();
  j["seed"] = seed;
  j["segregation_time"] = duration;
  j["ok"] = r.ok;
  j["failure"] = r.failure;
  j["order"] = r.order;  // NaN is written as null
  j["order_cg"] = r.order_cg;
  j["m_star"] = r.m_star;
  j["stripe_count_rs"] = r.stripes;
  j["wall_s"] = r.wall_s;
  j["version"] = trayseg_version();
  write_json_atomically(file, j);
}

// The kept runs into st.seg_runs (marked in st.seg_reused).
void load_kept_runs(Study& st) {
  const SegregationStage& sg = st.o.segregation;
  st.seg_runs.assign(st.seg_rows.size(), std::vector<SegregationRun>(std::size_t(sg.seeds)));
  st.seg_reused.assign(st.seg_rows.size(), std::vector<bool>(std::size_t(sg.seeds), false));
  std::size_t reused = 0;
  for (std::size_t j = 0; j < st.seg_rows.size(); ++j)
    for (int k = 0; k < sg.seeds; ++k) {
      const Setting& setting = st.settings[st.seg_rows[j]];
      const int seed = sg.first_seed + k;
      if (std::optional<SegregationRun> r = load_run(run_file(st, setting, seed), setting, seed, sg.duration)) {
        st.seg_runs[j][std::size_t(k)] = std::move(*r);
        st.seg_reused[j][std::size_t(k)] = true;
        ++reused;
      }
    }
  if (reused && st.o.progress)
    std::fprintf(stderr, "accuracy: segregation stage: %zu of %zu runs kept in %s/%s, reused\n", reused,
                 st.seg_rows.size() * std::size_t(sg.seeds), st.out.string().c_str(), kRunsFolder);
}

// The segregation runs not kept yet: seed k's packed state and noise, at
// each chosen setting; each is kept as soon as it ends.
void add_segregation_jobs(Study& st, std::vector<Job>& jobs) {
  const SegregationStage& sg = st.o.segregation;
  double cpu = 0;
  std::size_t todo = 0;
  for (std::size_t j = 0; j < st.seg_rows.size(); ++j)
    for (int k = 0; k < sg.seeds; ++k) {
      if (st.seg_reused[j][std::size_t(k)]) continue;
      const Setting& setting = st.settings[st.seg_rows[j]];
      cpu += st.ms[st.seg_rows[j]].cost.wall_per_sim_s * sg.duration;
      ++todo;
      jobs.push_back({[&st, &setting, &sg, j, k]() {
                        Model m = st.scene_model;
                        m.seed = std::uint64_t(sg.first_seed + k);
                        SegregationRun& r = st.seg_runs[j][std::size_t(k)];
                        r = measure_segregation_run(setting, m, st.packed.at(m.seed), sg.duration, st.guard);
                        keep_run(run_file(st, setting, int(m.seed)), setting, int(m.seed), sg.duration, r);
                      },
                      "segregation seed " + std::to_string(sg.first_seed + k) + " " + setting.label()});
    }
  if (todo && st.o.progress)
    std::fprintf(stderr, "accuracy: segregation stage, %zu settings x %d seeds x %g s, %zu of %zu runs to go: about %.2g CPU hours\n",
                 st.seg_rows.size(), sg.seeds, sg.duration, todo, st.seg_rows.size() * std::size_t(sg.seeds), cpu / 3600);
}

// Row i's deterministic cases and its ensemble runs.
void add_setting_jobs(Study& st, std::size_t i, std::vector<Job>& jobs) {
  const Setting& setting = st.settings[i];
  const bool lmp = setting.backend == "lammps";
  const fs::path dir = st.peer.work / folder(setting);
  jobs.push_back({[&st, i, lmp, dir]() {
                    Measurement& m = st.ms[i];
                    if (!lmp) {
                      m.det = measure_deterministic(m.setting, st.o.phases);
                      for (const std::string& f : m.det.failures)
                        std::fprintf(stderr, "note: %s: stopped: %s\n", m.setting.label().c_str(), f.c_str());
                      return;
                    }
                    try {  // a failed deck leaves the row's deterministic errors unmeasured
                      m.det = measure_lammps_deterministic(st.peer, m.setting.dt, dir / "deterministic");
                    } catch (const std::exception& e) {
                      std::fprintf(stderr, "note: %s: deterministic decks failed: %s\n", m.setting.label().c_str(),
                                   e.what());
                    }
                  },
                  "deterministic " + setting.label()});
  if (!st.o.statistical) return;
  for (int k = 0; k < st.o.stat.seeds; ++k)
    jobs.push_back({[&st, &setting, i, k, lmp, dir]() {
                      const std::uint64_t seed = std::uint64_t(k + 1);
                      StatRun& r = st.stat_runs[i][std::size_t(k)];
                      if (lmp) {
                        r = measure_lammps_stat_run(st.peer, setting.dt, st.scene, st.packed.at(seed), seed, st.o.stat,
                                                    dir / ("seed" + std::to_string(seed)));
                        return;
                      }
                      Model m = st.scene_model;
                      m.seed = seed;
                      r = measure_stat_run(setting, m, st.packed.at(seed), st.o.stat, st.guard);
                    },
                    "ensemble seed " + std::to_string(k + 1) + " " + setting.label()});
}

// 2. Deterministic, statistical and segregation measurements, `jobs` at a time.
void measure_the_rest(Study& st) {
  const AccuracyOptions& o = st.o;
  const SegregationStage& sg = o.segregation;
  // Each seed's packed state of the scene, built once for both ensembles.
  auto add_seeds = [&](int first, int count) {
    for (int k = 0; k < count; ++k) {
      Scenario s = st.scene;
      s.seed = std::uint64_t(first + k);
      if (!st.packed.count(s.seed)) st.packed[s.seed] = build_initial_state(s);
    }
  };
  if (o.statistical) add_seeds(1, o.stat.seeds);
  load_kept_runs(st);
  for (int k = 0; k < sg.seeds && !st.seg_rows.empty(); ++k) {
    bool needed = false;  // a seed whose runs are all kept needs no packing
    for (std::size_t j = 0; j < st.seg_rows.size(); ++j) needed = needed || !st.seg_reused[j][std::size_t(k)];
    if (needed) add_seeds(sg.first_seed + k, 1);
  }
  st.stat_runs.assign(st.settings.size(), std::vector<StatRun>(std::size_t(o.stat.seeds)));
  std::vector<Job> jobs;
  add_segregation_jobs(st, jobs);
  for (std::size_t i = 0; i < st.settings.size(); ++i) add_setting_jobs(st, i, jobs);
  // Longest first (segregation, then ensemble runs; within each, smallest dt,
  // then more sub-steps) so the pool ends together.
  auto rank = [](const Job& j) { return j.what.rfind("segregation", 0) == 0 ? 0 : j.what.rfind("ensemble", 0) == 0 ? 1 : 2; };
  std::stable_sort(jobs.begin(), jobs.end(), [&](const Job& a, const Job& b) { return rank(a) < rank(b); });
  if (o.progress) std::fprintf(stderr, "accuracy: %zu measurements on %d workers\n", jobs.size(), o.jobs);
  run_jobs(jobs, o.jobs, o.progress);
  for (std::size_t i = 0; o.statistical && i < st.settings.size(); ++i) {
    st.ms[i].stat = ensemble(st.stat_runs[i]);
    for (const auto& r : st.stat_runs[i])
      if (!r.ok) std::fprintf(stderr, "note: %s: a run failed: %s\n", st.settings[i].label().c_str(), r.failure.c_str());
  }
  for (std::size_t j = 0; j < st.seg_rows.size(); ++j) {
    st.ms[st.seg_rows[j]].seg = segregation_ensemble(st.seg_runs[j]);
    for (const auto& r : st.seg_runs[j])
      if (!r.ok)
        std::fprintf(stderr, "note: %s: a segregation run failed: %s\n", st.settings[st.seg_rows[j]].label().c_str(),
                     r.failure.c_str());
  }
}

// 3. Rows, Pareto fronts, files. `t_start`: when the command started.
void write_report(const Study& st, std::chrono::steady_clock::time_point t_start) {
  const fs::path& out = st.out;
  const std::vector<Measurement>& ms = st.ms;
  std::vector<AccuracyRow> rows;
  const Measurement* seg_base = st.seg_rows.empty() ? nullptr : &ms[st.seg_rows.front()];
  for (const auto& m : ms) rows.push_back(make_row(m, ms.front(), seg_base));
  mark_pareto(rows);
  write_measurements(out / "measurements.csv", ms);
  write_csv(out / "speed_vs_error.csv", rows);
  write_phase_scans(out / "phase_scan.csv", ms);
  if (!st.seg_rows.empty())
    write_segregation_runs(out / "segregation.csv", st.settings, st.seg_rows, st.seg_runs, st.o.segregation.first_seed);
  std::vector<Measurement> ref_ladder;
  std::vector<AccuracyRow> ref_rows;
  for (std::size_t i = 0; i < ms.size(); ++i)
    if (ms[i].setting.backend == "reference") {
      ref_ladder.push_back(ms[i]);
      ref_rows.push_back(rows[i]);
    }
  write_pareto_dat(out / "speed_vs_error_pareto.dat", rows);
  const PlotResult plot = gnuplot_figure(out, "speed_vs_error", plot_script(rows));
  if (!plot.ok) std::cerr << "warning: speed_vs_error.png not drawn: " << plot.message << "\n";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const std::string md = markdown(rows, default_tolerances(), st.o, convergence_section(ref_ladder, ref_rows),
                                  phase_section(ms, rows, st.o.phases), segregation_section(ms, rows, st.seg_rows, st.o),
                                  wall, st.lammps_note);
  std::ofstream(out / "speed_vs_error.md") << md;
  std::cout << md;
  std::cerr << "wrote " << out.string() << "/speed_vs_error.{csv,md,png,gp}, measurements.csv, phase_scan.csv"
            << (st.seg_rows.empty() ? "" : ", segregation.csv") << " in " << fmt(wall, "%.0f") << " s\n";
}

}  // namespace

int accuracy_command(const AccuracyOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  auto bad = [](const std::string& msg) {
    std::cerr << "error: " << msg << "\n";
    return kExitBadInput;
  };
  // Input checks before any work.
  Study st(o, o.out.empty() ? fs::path("runs/accuracy") : fs::path(o.out));
  // A folder that holds a segregation stage of the same scene and length
  // is continued (above); a --force run over anything else starts afresh.
  const bool staged = !o.segregation.settings.empty();
  const nlohmann::ordered_json identity = stage_identity(o);
  const FolderState folder_was = folder_state(st.out, identity);
  const bool continuing = staged && folder_was == FolderState::SameStage;
  try {
    try {
      st.scene = load_for_output(o.scenario, o.overrides, st.out, o.force || continuing, /*out_given=*/!o.out.empty(),
                                 ResourceOptions{1, {}, /*runs=*/false, 0});
    } catch (const ScenarioError& e) {
      if (staged && folder_was == FolderState::Other && fs::exists(st.out / kIdentityFile))
        throw ScenarioError(std::string(e.what()) + "; its segregation runs (" + kRunsFolder +
                            "/) are of another scenario, --set or --segregation-time, so they cannot be continued");
      throw;
    }
  } catch (const ScenarioError& e) {
    return bad(e.what());
  }
  st.scene_model = st.scene.model();
  st.guard = guard_limits(st.scene.init_max_overlap);
  if (const std::string why = check_options(o, st.scene_model); !why.empty()) return bad(why);
  if (const std::string why = make_settings(st); !why.empty()) return bad(why);
  try {
    fs::create_directories(st.out);
    if (!continuing) {  // a --force run: kept runs of another stage must not be taken for this one's
      fs::remove_all(st.out / kRunsFolder);
      fs::remove(st.out / kIdentityFile);
    }
    if (staged) {
      fs::create_directories(st.out / kRunsFolder);
      nlohmann::ordered_json id;
      id["identity"] = identity;
      write_json_atomically(st.out / kIdentityFile, id);
    }
    st.ms.resize(st.settings.size());
    for (std::size_t i = 0; i < st.settings.size(); ++i) st.ms[i].setting = st.settings[i];
    measure_costs(st);
    measure_the_rest(st);
    write_report(st, t_start);
  } catch (const ScenarioError& e) {
    return bad(e.what());
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace trayseg::accuracy
