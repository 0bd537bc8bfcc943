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
      const SegregationEnsemble& g = *m.seg;
      f << l << "segregation_order," << csv_num(g.order) << ",1\n" << l << "segregation_order_se," << csv_num(g.order_se) << ",1\n"
        << l << "segregation_order_sd," << csv_num(g.order_sd) << ",1\n"
        << l << "segregation_order_cg," << csv_num(g.order_cg) << ",1\n"
        << l << "segregation_order_cg_se," << csv_num(g.order_cg_se) << ",1\n"
        << l << "segregation_order_cg_sd," << csv_num(g.order_cg_sd) << ",1\n"
        << l << "m_star," << csv_num(g.m_star) << ",stripe pairs\n" << l << "m_star_se," << csv_num(g.m_star_se) << ",stripe pairs\n"
        << l << "m_star_sd," << csv_num(g.m_star_sd) << ",stripe pairs\n"
        << l << "stripe_count_rs," << csv_num(g.stripes) << ",stripe pairs\n"
        << l << "stripe_count_rs_se," << csv_num(g.stripes_se) << ",stripe pairs\n"
        << l << "stripe_count_rs_sd," << csv_num(g.stripes_sd) << ",stripe pairs\n"
        << l << "segregation_runs_ok," << m.seg->runs << ",1\n" << l << "segregation_runs_failed," << m.seg->failed << ",1\n";
    }
    f << l << "particle_steps_per_s," << csv_num(m.cost.particle_steps_per_s) << ",1/s\n"
      << l << "wall_per_sim_s," << csv_num(m.cost.wall_per_sim_s) << ",1\n"
      << l << "stable," << (m.cost.stable ? 1 : 0) << ",1\n";
  }
}

void write_phase_scans(const fs::path& file, const std::vector<Measurement>& ms) {
  std::ofstream f(file);
  f << "setting,case,phases,unmeasured,e_min,e_max,e_error_worst,e_error_mean,worst_phase,tc_error_worst,tc_error_mean\n";
  const auto cases = collision_cases();
  for (const auto& m : ms)
    for (std::size_t i = 0; i < m.det.scans.size() && i < cases.size(); ++i) {
      const PhaseScan& p = m.det.scans[i];
      f << "\"" << m.setting.label() << "\"," << cases[i].name() << "," << p.phases << "," << p.unmeasured << ","
        << csv_num(p.e_min) << "," << csv_num(p.e_max) << "," << csv_num(p.e_worst) << "," << csv_num(p.e_mean) << ","
        << csv_num(p.worst_phase) << "," << csv_num(p.tc_worst) << "," << csv_num(p.tc_mean) << "\n";
    }
}

std::string phase_section(const std::vector<Measurement>& ms, const std::vector<AccuracyRow>& rows, int phases) {
  std::ostringstream md;
  const auto cases = collision_cases();
  md << "Each of the " << cases.size() << " head-on cases (5 pair types x 5 speeds) at " << phases
     << " starts of the contact within a step: the initial gap is 0.01 cm + phase x v x dt, phase = k / " << phases
     << " (less the whole steps of free flight beyond the last two, which only shorten the approach). Errors against "
        "the law: |e / 0.8 - 1| and |t_c / t_c,law - 1|. worst: over cases and phases (the report's restitution and "
        "contact_time); mean: over cases and phases; phase 0: the one phase of the earlier reports (the 0.01 cm gap). "
        "Per case: phase_scan.csv. A row without a scan (LAMMPS: its decks start every contact at 2 ms) is judged on "
        "its one phase.\n\n";
  md << "| setting | restitution worst (case, phase) | restitution mean | restitution at phase 0 | contact_time worst | "
        "contact_time mean |\n|---|---|---|---|---|---|\n";
  const Model law = isolated_model(1e-6);
  for (std::size_t r = 0; r < ms.size(); ++r) {
    const Measurement& m = ms[r];
    if (m.setting.backend != "reference" || m.det.scans.size() != cases.size()) continue;
    std::size_t worst = 0;
    double single = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (!(m.det.scans[i].e_worst <= m.det.scans[worst].e_worst)) worst = i;
      if (i < m.det.collisions.size()) fold_max(single, rel(m.det.collisions[i].e, law.restitution));
    }
    const AccuracyRow& a = rows[r];
    md << "| " << m.setting.label() << " | " << fmt(a.error[kRestitution], "%.3e") << " (" << cases[worst].name()
       << ", " << fmt(m.det.scans[worst].worst_phase, "%.2f") << ") | " << fmt(a.restitution_mean, "%.3e") << " | "
       << fmt(single, "%.3e") << " | " << fmt(a.error[kContactTime], "%.3e") << " | " << fmt(a.contact_time_mean, "%.3e")
       << " |\n";
  }
  md << "\nWorst |e / 0.8 - 1| per pair type over its 5 speeds and the phases:\n\n| setting |";
  for (std::size_t i = 0; i < cases.size(); i += 5) md << " " << cases[i].name().substr(0, cases[i].name().find('@')) << " |";
  md << "\n|---|---|---|---|---|---|\n";
  for (const auto& m : ms) {
    if (m.setting.backend != "reference" || m.det.scans.size() != cases.size()) continue;
    md << "| " << m.setting.label() << " |";
    for (std::size_t i = 0; i < cases.size(); i += 5) {
      double w = 0;
      for (std::size_t k = i; k < i + 5 && k < cases.size(); ++k) fold_max(w, m.det.scans[k].e_worst);
      md << " " << fmt(w, "%.3e") << " |";
    }
    md << "\n";
  }
  return md.str();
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
  amp = d.error[kFreeAmplitude]; phase = d.error[kFreePhase]; chain = d.error[kChain];
  // e and t_c at one phase per case (the report's errors are against the law, over the phases)
  for (std::size_t i = 0; i < a.det.collisions.size() && i < b.det.collisions.size(); ++i) {
    fold_max(e, rel(b.det.collisions[i].e, a.det.collisions[i].e));
    fold_max(tc, rel(b.det.collisions[i].tc, a.det.collisions[i].tc));
  }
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
     << "| restitution (one phase per case) | " << fmt(e, "%.2e") << " |\n| contact_time (one phase per case) | "
     << fmt(tc, "%.2e") << " |\n"
     << "| chain (v_impact) | " << fmt(chain, "%.2e") << " |\n\n"
     << "Against the closed forms at dt = " << fmt(a.setting.dt, "%g") << " s: restitution max |e/0.8 - 1| = "
     << fmt(e_law, "%.2e") << " (over the phases: " << fmt(ref_rows.front().error[kRestitution], "%.2e")
     << "), contact time max relative " << fmt(tc_law, "%.2e") << " (over the phases: "
     << fmt(ref_rows.front().error[kContactTime], "%.2e") << ")"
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
std::string peer_section(const std::vector<AccuracyRow>& rows, const std::string& lammps_note,
                         const std::array<double, kObservableCount>& tol) {
  std::ostringstream md;
  const Recommendation seg = recommend(rows, "reference", tol, kSegregationGroup);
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
    if (seg.row >= 0 && seg.failed.empty()) {
      const AccuracyRow& s = rows[std::size_t(seg.row)];
      md << " Time to a segregation result: the cheapest reference setting whose segregation is within tolerance of the "
            "baseline, " << s.setting.label() << ", " << fmt(s.cost.wall_per_sim_s, "%.3g")
         << " wall s per simulated s: **" << fmt(l.cost.wall_per_sim_s / s.cost.wall_per_sim_s, "%.1f")
         << "x** less time than this LAMMPS row (issue 20's target: 100x).";
    } else if (seg.row >= 0) {
      md << " Time to a segregation result: no reference setting measured by the segregation stage passes its tolerances.";
    } else {
      md << " Time to a segregation result: not measured (no reference setting in --segregation).";
    }
    md << "\n";
  }
  if (!any && lammps_note.empty()) md << "No LAMMPS rows (--no-lammps).\n";
  return md.str();
}

// One row per segregation setting and seed.
void write_segregation_runs(const fs::path& file, const std::vector<Setting>& settings, const std::vector<std::size_t>& seg_rows,
                            const std::vector<std::vector<SegregationRun>>& runs, int first_seed) {
  std::ofstream f(file);
  f << "setting,seed,ok,order,m_star,order_cg,stripe_count_rs,wall_s,failure\n";
  for (std::size_t j = 0; j < seg_rows.size(); ++j)
    for (std::size_t k = 0; k < runs[j].size(); ++k) {
      const SegregationRun& r = runs[j][k];
      std::string why = r.failure;
      for (char& c : why)
        if (c == '"' || c == '\n') c = '\'';
      f << "\"" << settings[seg_rows[j]].label() << "\"," << first_seed + int(k) << "," << (r.ok ? 1 : 0) << ","
        << csv_num(r.order) << "," << (r.ok ? std::to_string(r.m_star) : std::string()) << "," << csv_num(r.order_cg)
        << "," << (r.ok ? std::to_string(r.stripes) : std::string()) << "," << csv_num(r.wall_s)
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
  md << "Means +- standard error (sd) over the seeds; errors |mean - mean_base| +- sqrt(se^2 + se_base^2).\n\n"
        "| setting | runs ok / failed | order | order_cg | m* | stripe count (real space) | segregation_order error | "
        "segregation_order_cg error | stripe_count error | stripe_count_rs error | wall s per run, from its cost / "
        "measured (mean) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto tol = default_tolerances();
  for (std::size_t i : seg_rows) {
    const Measurement& m = ms[i];
    const AccuracyRow& r = rows[i];
    const SegregationEnsemble& e = *m.seg;
    auto err = [&](int k) {
      const double v = r.error[std::size_t(k)], b = r.error_bar[std::size_t(k)];
      return std::isfinite(v) ? fmt(v, "%.3g") + " +- " + fmt(b, "%.2g") + (v <= tol[std::size_t(k)] ? "" : " (fails)")
                              : std::string(std::isinf(v) ? "runs failed" : "");
    };
    auto val = [](double mean, double se, double sd, const char* f) {
      return fmt(mean, f) + " +- " + fmt(se, f) + " (" + fmt(sd, f) + ")";
    };
    md << "| " << m.setting.label() << " | " << e.runs << " / " << e.failed << " | "
       << val(e.order, e.order_se, e.order_sd, "%.4f") << " | " << val(e.order_cg, e.order_cg_se, e.order_cg_sd, "%.4f")
       << " | " << val(e.m_star, e.m_star_se, e.m_star_sd, "%.2f") << " | " << val(e.stripes, e.stripes_se, e.stripes_sd, "%.2f")
       << " | " << err(kSegregationOrder) << " | " << err(kSegregationOrderCg) << " | " << err(kStripeCount) << " | "
       << err(kStripeCountRs) << " | " << fmt(m.cost.wall_per_sim_s * g.duration, "%.3g") << " / " << fmt(e.wall_s, "%.3g")
       << " |\n";
  }
  // Resolution: the error bar of a difference of two ensembles of n seeds
  // with the baseline's spread is sqrt(2) sd / sqrt(n); it resolves a
  // tolerance when it is at most half of it (a difference of one tolerance is
  // then two error bars).
  const SegregationEnsemble& b = *base.seg;
  md << "\nResolution at " << b.runs << " seeds (error bar sqrt(2) sd / sqrt(n) with the baseline's sd, against half "
        "the tolerance; seeds needed: 8 sd^2 / tol^2):";
  const std::pair<int, double> spread[] = {{kSegregationOrder, b.order_sd}, {kSegregationOrderCg, b.order_cg_sd},
                                           {kStripeCount, b.m_star_sd}, {kStripeCountRs, b.stripes_sd}};
  for (const auto& [k, sd] : spread) {
    const double t = tol[std::size_t(k)], bar = std::sqrt(2.0) * sd / std::sqrt(double(std::max(1, b.runs)));
    md << " " << observable_name(k) << " tolerance " << fmt(t, "%g") << ", bar " << fmt(bar, "%.3g") << " ("
       << (bar <= t / 2 ? "resolved" : "not resolved") << "; seeds needed " << fmt(std::ceil(8 * sd * sd / (t * t)), "%g")
       << ")" << (k == kStripeCountRs ? ".\n" : ";");
  }
  return md.str();
}

std::string markdown(const std::vector<AccuracyRow>& rows, const std::array<double, kObservableCount>& tol,
                     const AccuracyOptions& o, const std::string& convergence, const std::string& phases,
                     const std::string& segregation, double wall_total, const std::string& lammps_note) {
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
  md << "Per group of observables, the cheapest setting whose errors in that group are within their tolerances "
        "(contact: free_amplitude, free_phase, restitution, contact_time, chain, each at this dt and every smaller dt "
        "of the backend's ladder, since the worst case over the phases is not monotonic in dt; statistical: kT_big, "
        "kT_small, wall_pressure, gr_distance, on their point estimates; segregation: segregation_order, "
        "segregation_order_cg, stripe_count, stripe_count_rs, among the --segregation settings), then the one setting "
        "passing all of them.\n\n";
  for (const auto& b : backends) {
    if (recommend(rows, b, tol).row < 0) continue;
    md << "- **" << b << "**:\n";
    for (int g = -1; g < kGroupCount; ++g) {
      const Recommendation rec = recommend(rows, b, tol, g);
      md << "  - " << (g < 0 ? "every observable" : group_name(g)) << ": ";
      if (rec.row < 0) {
        md << "not measured at any " << b << " setting.\n";
        continue;
      }
      const auto& r = rows[std::size_t(rec.row)];
      md << r.setting.label() << ", " << fmt(r.cost.wall_per_sim_s, "%.3g") << " wall s per simulated s, "
         << fmt(r.cost.particle_steps_per_s, "%.3g") << " particle-steps/s; ";
      if (rec.failed.empty() && g < 0) {
        md << "every error within its tolerance.\n";
      } else if (rec.failed.empty()) {
        md << "within tolerance:";
        for (int k = 0; k < kObservableCount; ++k) {
          const double e = r.error[std::size_t(k)], eb = r.error_bar[std::size_t(k)];
          if ((g >= 0 && group_of(k) != g) || !std::isfinite(e)) continue;
          md << " " << observable_name(k) << " " << fmt(e, "%.3g") << (eb > 0 ? " +- " + fmt(eb, "%.2g") : std::string())
             << (eb > tol[std::size_t(k)] / 2 ? " (unresolved: error bar above half the tolerance)" : "");
        }
        md << ".\n";
      } else {
        md << "no setting passes; the cheapest of those failing the fewest, failing:";
        for (int f : rec.failed)
          md << " " << observable_name(f) << " (" << fmt(judged_error(rows, std::size_t(rec.row), f), "%.3g") << ")";
        md << ".\n";
      }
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
  md << "\n## Restitution and contact time over the contact-start phase\n\n" << phases;
  md << "\n## Convergence of the reference\n\n" << convergence;
  md << "\n## LAMMPS as a peer\n\n" << peer_section(rows, lammps_note, tol);
  md << "\n## Segregation after a fixed time\n\n" << segregation;
  return md.str();
}

}  // namespace trayseg::accuracy::detail
