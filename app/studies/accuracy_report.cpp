// `trayseg accuracy`: the report: speed_vs_error.{csv,md,gp}, the Pareto
// fronts, measurements.csv and segregation.csv.
#include "app/studies/accuracy_internal.hpp"

#include "physics/analysis/observables.hpp"
#include "physics/model/constants.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace trayseg::accuracy::detail {

namespace fs = std::filesystem;

void write_measurements(const fs::path& file, const std::vector<Measurement>& ms) {
  std::ofstream f(file);
  f << "setting,quantity,value,unit\n";
  const auto cases = collision_cases();
  const auto chains = chain_cases();
  for (const auto& m : ms) {
    const std::string l = "\"" + m.setting.label() + "\",";
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      const auto& fd = m.det.free[std::size_t(sp)];
      const std::string p = std::string("free-") + species_name(sp);
      f << l << p << " v_amp," << csv_num(fd.v_amp) << ",cm/s\n" << l << p << " v_lag," << csv_num(fd.v_lag) << ",rad\n"
        << l << p << " x_amp," << csv_num(fd.x_amp) << ",cm\n" << l << p << " x_lag," << csv_num(fd.x_lag) << ",rad\n";
    }
    for (std::size_t i = 0; i < m.det.collisions.size() && i < cases.size(); ++i)
      f << l << cases[i].name() << " e," << csv_num(m.det.collisions[i].e) << ",1\n"
        << l << cases[i].name() << " t_c," << csv_num(m.det.collisions[i].tc) << ",s\n";
    for (std::size_t i = 0; i < m.det.chains.size() && i < chains.size(); ++i)
      for (int j = 0; j < 3; ++j)
        f << l << chains[i].name() << " v" << j << "," << csv_num(m.det.chains[i][std::size_t(j)]) << ",v_impact\n";
    if (m.stat) {
      f << l << "kT_big," << csv_num(m.stat->kT[0]) << ",erg\n" << l << "kT_big_se," << csv_num(m.stat->kT_se[0]) << ",erg\n"
        << l << "kT_small," << csv_num(m.stat->kT[1]) << ",erg\n" << l << "kT_small_se," << csv_num(m.stat->kT_se[1]) << ",erg\n"
        << l << "wall_pressure," << csv_num(m.stat->pressure) << ",dyn/cm\n"
        << l << "wall_pressure_se," << csv_num(m.stat->pressure_se) << ",dyn/cm\n"
        << l << "stat_runs_ok," << m.stat->runs << ",1\n" << l << "stat_runs_failed," << m.stat->failed << ",1\n";
    }
    if (m.seg) {
      f << l << "segregation_order," << csv_num(m.seg->order) << ",1\n"
        << l << "segregation_order_se," << csv_num(m.seg->order_se) << ",1\n"
        << l << "m_star," << csv_num(m.seg->m_star) << ",stripe pairs\n"
        << l << "m_star_se," << csv_num(m.seg->m_star_se) << ",stripe pairs\n"
        << l << "segregation_runs_ok," << m.seg->runs << ",1\n" << l << "segregation_runs_failed," << m.seg->failed << ",1\n";
    }
    f << l << "particle_steps_per_s," << csv_num(m.cost.particle_steps_per_s) << ",1/s\n"
      << l << "wall_per_sim_s," << csv_num(m.cost.wall_per_sim_s) << ",1\n"
      << l << "stable," << (m.cost.stable ? 1 : 0) << ",1\n";
  }
}

// Convergence of the reference: each deterministic quantity at the two
// smallest dt, and the largest dt at which each observable's error is still
// within 1% (relative; phase: 0.01 rad).
std::string convergence_section(const std::vector<Measurement>& ref_ladder, const std::vector<AccuracyRow>& ref_rows) {
  std::ostringstream md;
  if (ref_ladder.size() < 2) return "Only one reference dt: convergence not shown.\n";
  const Measurement &a = ref_ladder[0], &b = ref_ladder[1];
  double amp = 0, phase = 0, e = 0, tc = 0, chain = 0;
  const AccuracyRow d = make_row(b, a);
  amp = d.error[kFreeAmplitude]; phase = d.error[kFreePhase]; e = d.error[kRestitution];
  tc = d.error[kContactTime]; chain = d.error[kChain];
  double e_law = 0, tc_law = 0;
  const Model m = isolated_model(a.setting.dt);
  const auto cases = collision_cases();
  for (std::size_t i = 0; i < cases.size() && i < a.det.collisions.size(); ++i) {
    const auto pc = cases[i].b < 0 ? m.wall(cases[i].a) : m.pair(cases[i].a, cases[i].b);
    fold_max(e_law, rel(a.det.collisions[i].e, m.restitution));
    fold_max(tc_law, rel(a.det.collisions[i].tc, pc.contact_time));
  }
  double free_exact = 0;
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    const Model pm;
    const FreeResponse u = free_response(kPaperDrive, pm.species[std::size_t(sp)].mass / pm.species[std::size_t(sp)].drag);
    fold_max(free_exact, rel(a.det.free[std::size_t(sp)].v_amp, u.velocity_amplitude));
  }
  md << "Converged reference: dt = " << fmt(a.setting.dt, "%g") << " s. Largest difference to dt = "
     << fmt(b.setting.dt, "%g") << " s:\n\n"
     << "| observable | difference " << fmt(b.setting.dt, "%g") << " vs " << fmt(a.setting.dt, "%g") << " |\n|---|---|\n"
     << "| free_amplitude | " << fmt(amp, "%.2e") << " |\n| free_phase (rad) | " << fmt(phase, "%.2e") << " |\n"
     << "| restitution | " << fmt(e, "%.2e") << " |\n| contact_time | " << fmt(tc, "%.2e") << " |\n"
     << "| chain (v_impact) | " << fmt(chain, "%.2e") << " |\n\n"
     << "Against the closed forms at dt = " << fmt(a.setting.dt, "%g") << " s: restitution max |e/0.8 - 1| = "
     << fmt(e_law, "%.2e") << ", contact time max relative " << fmt(tc_law, "%.2e")
     << ", free-disc velocity amplitude (eq. 5) max relative " << fmt(free_exact, "%.2e") << ".\n\n";
  md << "Largest reference dt with the error within 1% (phase: 0.01 rad), on the ladder:\n\n| observable | largest dt passing (s) | first dt failing (s) |\n|---|---|---|\n";
  for (int o = 0; o < kObservableCount; ++o) {
    if (measured_at_chosen_settings(o)) continue;  // not against the converged reference: its own section
    double pass = kNaN, fail = kNaN;
    for (const auto& r : ref_rows) {  // ascending dt
      const double err = r.error[std::size_t(o)];
      if (std::isnan(err) && r.cost.stable) continue;
      const bool ok = err <= 0.01;
      if (ok && std::isnan(fail)) pass = r.setting.dt;
      if (!ok && std::isnan(fail)) fail = r.setting.dt;
    }
    md << "| " << observable_name(o) << " | " << (std::isnan(pass) ? "none" : fmt(pass, "%g")) << " | "
       << (std::isnan(fail) ? "none on the ladder" : fmt(fail, "%g")) << " |\n";
  }
  md << "\n(For kT, pressure and g(r) the errors include the ensemble noise; see the error bars.)\n";
  return md.str();
}

void write_csv(const fs::path& file, const std::vector<AccuracyRow>& rows) {
  std::ofstream f(file);
  f << "backend,setting,dt_s,velocity_iterations,substeps,observable,error,error_bar,wall_s_per_sim_s,"
       "particle_steps_per_s,stable,pareto\n";
  for (const auto& r : rows)
    for (int o = 0; o < kObservableCount; ++o)
      f << r.setting.backend << ",\"" << r.setting.label() << "\"," << fmt(r.setting.dt, "%g") << ","
        << r.setting.velocity_iterations << "," << r.setting.substeps << "," << observable_name(o) << ","
        << csv_num(r.error[std::size_t(o)]) << "," << csv_num(r.error_bar[std::size_t(o)]) << ","
        << csv_num(r.cost.wall_per_sim_s) << "," << csv_num(r.cost.particle_steps_per_s) << ","
        << (r.cost.stable ? 1 : 0) << "," << (r.pareto[std::size_t(o)] ? 1 : 0) << "\n";
}

// Each backend's Pareto front per observable, sorted by cost, one gnuplot
// index block (two blank lines) per (backend, observable), in plot order.
void write_pareto_dat(const fs::path& file, const std::vector<AccuracyRow>& rows) {
  std::vector<std::string> backends;
  for (const auto& r : rows)
    if (std::find(backends.begin(), backends.end(), r.setting.backend) == backends.end()) backends.push_back(r.setting.backend);
  std::ofstream f(file);
  for (const auto& b : backends)
    for (int o = 0; o < kObservableCount; ++o) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& r : rows)
        if (r.setting.backend == b && r.pareto[std::size_t(o)] && r.error[std::size_t(o)] > 0)
          pts.push_back({r.cost.wall_per_sim_s, r.error[std::size_t(o)]});
      std::sort(pts.begin(), pts.end());
      f << "# " << b << " " << observable_name(o) << ": wall s per simulated s, error\n";
      if (pts.empty()) f << "NaN,NaN\n";
      for (const auto& p : pts) f << fmt(p.first, "%.8g") << "," << fmt(p.second, "%.8g") << "\n";  // the plot reads ','-separated
      f << "\n\n";
    }
}

std::string plot_script(const std::vector<AccuracyRow>& rows) {
  // Points: every setting (a marker per observable, colour per backend);
  // lines: each backend's Pareto front per observable. Zero errors (the
  // converged reference against itself) cannot be drawn on log axes.
  std::vector<std::string> backends;
  for (const auto& r : rows)
    if (std::find(backends.begin(), backends.end(), r.setting.backend) == backends.end()) backends.push_back(r.setting.backend);
  std::ostringstream g;
  g << "# speed_vs_error.csv columns: 1 backend, 6 observable, 7 error, 9 wall s per simulated s, 12 pareto\n"
       "set terminal pngcairo size 1400,900 font ',10'\nset output 'speed_vs_error.png'\n"
       "set termoption noenhanced\nset datafile separator ','\nset logscale xy\nset key outside right top\n"
       "set xlabel 'cost: wall seconds per simulated second (one thread, 993 discs)'\n"
       "set ylabel 'error against the converged reference (relative; phase in rad; segregation against its baseline)'\n"
       "set title 'trayseg accuracy: error against cost; lines join each backend''s Pareto front'\n"
       "sel(b,o,p) = (strcol(1) eq b && strcol(6) eq o && (p == 0 || column(12) == 1) && column(7) > 0) ? column(7) : NaN\n";
  g << "plot ";
  bool first = true;
  const char* colors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7"};
  for (std::size_t bi = 0; bi < backends.size(); ++bi)
    for (int o = 0; o < kObservableCount; ++o) {
      const std::string b = backends[bi], on = observable_name(o);
      const std::string c = colors[bi % 4];
      if (!first) g << ", \\\n     ";
      first = false;
      g << "'speed_vs_error.csv' every ::1 using 9:(sel('" << b << "','" << on << "',0)) with points pt " << (o + 1)
        << " lc rgb '" << c << "' title '" << b << " " << on << "', \\\n     "
        << "'speed_vs_error_pareto.dat' index " << (bi * kObservableCount + std::size_t(o))
        << " using 1:2 with lines lc rgb '" << c << "' dt " << (o % 5 + 1) << " notitle";
    }
  g << "\n";
  return g.str();
}

// The reference against LAMMPS in this run: throughput at the same dt, and
// the time per simulated second at the cheapest reference dt whose
// statistical results the ensemble cannot tell from the converged reference
// (each of kT_big, kT_small, wall_pressure, gr_distance within 2 error bars),
// against LAMMPS at the paper's dt.
std::string peer_section(const std::vector<AccuracyRow>& rows, const std::string& lammps_note) {
  std::ostringstream md;
  if (!lammps_note.empty()) md << lammps_note << "\n\n";
  const AccuracyRow* best = nullptr;
  for (const auto& r : rows) {
    if (r.setting.backend != "reference" || !r.cost.stable) continue;
    bool ok = true;
    for (int k : {kKTBig, kKTSmall, kWallPressure, kGrDistance}) {
      const double e = r.error[std::size_t(k)], b = r.error_bar[std::size_t(k)];
      ok = ok && std::isfinite(e) && e <= 2 * b;
    }
    if (ok && (!best || r.cost.wall_per_sim_s < best->cost.wall_per_sim_s)) best = &r;
  }
  bool any = false;
  for (const auto& l : rows) {
    if (l.setting.backend != "lammps") continue;
    any = true;
    if (!std::isfinite(l.cost.particle_steps_per_s)) {
      md << "- " << l.setting.label() << ": not measured (lmp failed; the notes on stderr say why).\n";
      continue;
    }
    const AccuracyRow* same = nullptr;
    for (const auto& r : rows)
      if (r.setting.backend == "reference" && r.setting.dt == l.setting.dt) same = &r;
    md << "- " << l.setting.label() << ": " << fmt(l.cost.particle_steps_per_s, "%.3g") << " particle-steps/s, "
       << fmt(l.cost.wall_per_sim_s, "%.3g") << " wall s per simulated s (LAMMPS's loop time, one process, one core).";
    if (same)
      md << " The reference at the same dt: " << fmt(same->cost.particle_steps_per_s, "%.3g")
         << " particle-steps/s, **" << fmt(same->cost.particle_steps_per_s / l.cost.particle_steps_per_s, "%.2f")
         << "x** LAMMPS (issue 6's target: 3x).";
    if (best)
      md << " Cheapest reference setting statistically indistinguishable from the converged one (kT, wall pressure, g(r) "
            "each within 2 error bars): " << best->setting.label() << ", " << fmt(best->cost.wall_per_sim_s, "%.3g")
         << " wall s per simulated s: **" << fmt(l.cost.wall_per_sim_s / best->cost.wall_per_sim_s, "%.1f")
         << "x** less time than this LAMMPS row per simulated second (issue 6's target: 10x at the paper's dt).";
    else
      md << " No reference setting was statistically indistinguishable from the converged one (or the statistical part was skipped).";
    md << "\n";
  }
  if (!any && lammps_note.empty()) md << "No LAMMPS rows (--no-lammps).\n";
  return md.str();
}

// One row per segregation setting and seed.
void write_segregation_runs(const fs::path& file, const std::vector<Setting>& settings, const std::vector<std::size_t>& seg_rows,
                            const std::vector<std::vector<SegregationRun>>& runs, int first_seed) {
  std::ofstream f(file);
  f << "setting,seed,ok,order,m_star,wall_s,failure\n";
  for (std::size_t j = 0; j < seg_rows.size(); ++j)
    for (std::size_t k = 0; k < runs[j].size(); ++k) {
      const SegregationRun& r = runs[j][k];
      std::string why = r.failure;
      for (char& c : why)
        if (c == '"' || c == '\n') c = '\'';
      f << "\"" << settings[seg_rows[j]].label() << "\"," << first_seed + int(k) << "," << (r.ok ? 1 : 0) << ","
        << csv_num(r.order) << "," << (r.ok ? std::to_string(r.m_star) : std::string()) << "," << csv_num(r.wall_s)
        << ",\"" << why << "\"\n";
    }
}

// The segregation stage's table, or how to switch it on.
std::string segregation_section(const std::vector<Measurement>& ms, const std::vector<AccuracyRow>& rows,
                                const std::vector<std::size_t>& seg_rows, const AccuracyOptions& o) {
  std::ostringstream md;
  const SegregationStage& g = o.segregation;
  if (seg_rows.empty()) {
    md << "Not measured in this run. `--segregation reference:6e-6 reference:2.5e-5 box2d:1e-3:8:1` measures the "
          "order parameter and the stripe count after `--segregation-time` (100 s) over `--segregation-seeds` (8) "
          "seeds at those settings; the first is the baseline. It costs hours: see docs/accuracy.md.\n";
    return md.str();
  }
  const Measurement& base = ms[seg_rows.front()];
  const double conv_cost = ms.front().cost.wall_per_sim_s;
  md << "Order parameter and stripe count m* of the end state after " << fmt(g.duration, "%g") << " s, seeds "
     << g.first_seed << ".." << g.first_seed + g.seeds - 1 << " (each from its own packed state). Errors against the "
     << "baseline " << base.setting.label() << " (the first --segregation setting), not against the converged "
     << "reference: one such run at " << ms.front().setting.label() << " would take about "
     << fmt(conv_cost * g.duration, "%.3g") << " wall s at its measured cost. Measured wall times include whatever else "
     << "ran at once (--jobs). Per-seed values: segregation.csv.\n\n";
  md << "| setting | runs ok / failed | order parameter (mean +- s.e.) | m* (mean +- s.e.) | segregation_order error | "
        "stripe_count error | wall s per run, from its cost / measured (mean) |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i : seg_rows) {
    const Measurement& m = ms[i];
    const AccuracyRow& r = rows[i];
    const SegregationEnsemble& e = *m.seg;
    auto err = [&](int k) {
      const double v = r.error[std::size_t(k)], b = r.error_bar[std::size_t(k)];
      return std::isfinite(v) ? fmt(v, "%.3g") + " +- " + fmt(b, "%.2g") : std::string(std::isinf(v) ? "runs failed" : "");
    };
    md << "| " << m.setting.label() << " | " << e.runs << " / " << e.failed << " | " << fmt(e.order, "%.4f") << " +- "
       << fmt(e.order_se, "%.4f") << " | " << fmt(e.m_star, "%.2f") << " +- " << fmt(e.m_star_se, "%.2f") << " | "
       << err(kSegregationOrder) << " | " << err(kStripeCount) << " | " << fmt(m.cost.wall_per_sim_s * g.duration, "%.3g")
       << " / " << fmt(e.wall_s, "%.3g") << " |\n";
  }
  return md.str();
}

std::string markdown(const std::vector<AccuracyRow>& rows, const std::array<double, kObservableCount>& tol,
                     const AccuracyOptions& o, const std::string& convergence, const std::string& segregation,
                     double wall_total, const std::string& lammps_note) {
  std::ostringstream md;
  md << "# Speed against error\n\nScene for cost and statistics: " << o.scenario
     << ". Cost on one thread, all settings timed one after the other in this run. Errors against the converged reference ("
     << rows.front().setting.label() << "); statistical part: " << o.stat.seeds << " seeds, " << fmt(o.stat.duration, "%g")
     << " s each, averaged over [" << fmt(o.stat.equilibrate, "%g") << ", " << fmt(o.stat.duration, "%g")
     << "] s, samples every " << fmt(o.stat.sample_interval, "%g") << " s" << (o.statistical ? "" : " (skipped)")
     << ". Wall time of the command: " << fmt(wall_total, "%.0f") << " s.\n\n";
  md << "Tolerances of the recommendation:";
  for (int k = 0; k < kObservableCount; ++k) md << " " << observable_name(k) << " " << fmt(tol[std::size_t(k)], "%g") << (k + 1 < kObservableCount ? "," : ".\n\n");
  md << "## Recommended settings\n\n";
  std::vector<std::string> backends;
  for (const auto& r : rows)
    if (std::find(backends.begin(), backends.end(), r.setting.backend) == backends.end()) backends.push_back(r.setting.backend);
  for (const auto& b : backends) {
    const Recommendation rec = recommend(rows, b, tol);
    if (rec.row < 0) continue;
    const auto& r = rows[std::size_t(rec.row)];
    md << "- **" << b << "**: " << r.setting.label() << ": " << fmt(r.cost.wall_per_sim_s, "%.3g")
       << " wall s per simulated s, " << fmt(r.cost.particle_steps_per_s, "%.3g") << " particle-steps/s; ";
    if (rec.failed.empty()) md << "every error within its tolerance.\n";
    else {
      md << "no setting passes every tolerance; this is the cheapest of those failing the fewest, failing:";
      for (int f : rec.failed) md << " " << observable_name(f) << " (" << fmt(r.error[std::size_t(f)], "%.3g") << ")";
      md << ".\n";
    }
  }
  md << "\n## All settings\n\nErrors as defined in app/studies/accuracy.hpp (relative unless noted; phase in rad; "
        "statistical ones +- their ensemble error bar; segregation_order and stripe_count against the segregation "
        "baseline, at the --segregation settings only). `*`: on the backend's Pareto front for that observable. "
        "Empty: not measured or unstable.\n\n| setting | wall s / sim s | particle-steps/s | stable |";
  for (int k = 0; k < kObservableCount; ++k) md << " " << observable_name(k) << " |";
  md << "\n|---|---|---|---|";
  for (int k = 0; k < kObservableCount; ++k) md << "---|";
  md << "\n";
  for (const auto& r : rows) {
    md << "| " << r.setting.label() << " | " << fmt(r.cost.wall_per_sim_s, "%.3g") << " | "
       << fmt(r.cost.particle_steps_per_s, "%.3g") << " | " << (r.cost.stable ? "yes" : "NO") << " |";
    for (int k = 0; k < kObservableCount; ++k) {
      const double e = r.error[std::size_t(k)], eb = r.error_bar[std::size_t(k)];
      md << " ";
      if (std::isfinite(e)) {
        md << fmt(e, "%.2e");
        if (eb > 0) md << " +- " << fmt(eb, "%.1e");
        if (r.pareto[std::size_t(k)]) md << "*";
      }
      md << " |";
    }
    md << "\n";
  }
  md << "\n## Convergence of the reference\n\n" << convergence;
  md << "\n## LAMMPS as a peer\n\n" << peer_section(rows, lammps_note);
  md << "\n## Segregation after a fixed time\n\n" << segregation;
  return md.str();
}

}  // namespace trayseg::accuracy::detail
