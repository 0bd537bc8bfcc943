// The samples of `trayseg compare`, compare.json and compare.gp
// (compare_parts.hpp).
#include "app/io/summary.hpp"
#include "app/studies/compare_parts.hpp"
#include "app/util/format.hpp"
#include "physics/analysis/moments.hpp"
#include "physics/analysis/observables.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace trayseg::compare_detail {

namespace {

// A JSON number, or null for NaN and infinities (JSON has no such numbers).
nlohmann::ordered_json num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

std::string csv_number(double v) { return format_number(v, "%.9g"); }

nlohmann::ordered_json stat_block(const std::vector<Sample>& S, std::size_t from, double (*get)(const Obs&)) {
  auto mean_sd = [&](bool b2d) {
    std::vector<double> v;
    for (std::size_t k = from; k < S.size(); ++k) {
      const double x = get(b2d ? S[k].b2d : S[k].ref);
      if (std::isfinite(x)) v.push_back(x);
    }
    const Moments m = moments(v);
    return std::pair<double, double>{m.mean, m.sd};
  };
  const auto [mr, sr] = mean_sd(false);
  const auto [mb, sb] = mean_sd(true);
  nlohmann::ordered_json j;
  j["reference"] = num(mr);
  j["box2d"] = num(mb);
  j["difference"] = num(mb - mr);
  j["relative_difference"] = num(mr != 0 ? (mb - mr) / std::abs(mr) : kNaN);
  j["reference_sd"] = num(sr);
  j["box2d_sd"] = num(sb);
  return j;
}

int mode_of(const std::vector<Sample>& S, std::size_t from, bool b2d) {
  std::map<int, int> c;
  for (std::size_t k = from; k < S.size(); ++k) ++c[b2d ? S[k].b2d.m_star : S[k].ref.m_star];
  int best = 0, n = -1;
  for (const auto& [m, k] : c)
    if (k > n) {
      best = m;
      n = k;
    }
  return best;
}

// Own steps: each backend's step and where it came from.
nlohmann::ordered_json own_steps_json(const ReportInput& in) {
  const CompareSteps& c = *in.steps;
  return {
      {"reference_dt", c.reference_dt},
      {"box2d_dt", c.box2d_dt},
      {"reference_rule", "run.dt of the scenario, at most reference_dt_limit (else refused)"},
      {"reference_dt_limit", kCompareReferenceMaxDt},
      {"reference_dt_limit_source", "docs/accuracy.md: the full report's reference step, every error within its "
                                    "tolerance at its one contact phase (the cheapest step per observable: "
                                    "contacts 1.5e-5 s, statistics and segregation 2e-4 s)"},
      {"box2d_rule", c.box2d_automatic ? "automatic from the area fraction (box2d.dt = 0)" : "box2d.dt"},
      {"reference_stability_limit", c.common.reference_limit},
      {"stiffest_contact", c.common.stiffest},
      {"reference_warnings", *in.reference_warnings},
  };
}

nlohmann::ordered_json time_step_json(const ReportInput& in) {
  if (!in.steps->same_step) return own_steps_json(in);
  const CompareTimeStep& ts = in.steps->common;
  return {
      {"dt", ts.dt},
      {"box2d_dt", ts.box2d_dt},
      {"reference_stability_limit", ts.reference_limit},
      {"stiffest_contact", ts.stiffest},
      {"cap", ts.cap},
      {"cap_rule", "0.5 x the stability limit of the stiffest isolated contact, rounded down to two "
                   "significant digits (several contacts at once are stiffer than one; at the bare "
                   "limit the stripes state heats up without bound)"},
      {"capped", ts.capped},
      {"note", ts.capped ? "Box2D's step is above the reference's cap: both backends run at the cap, "
                           "the largest step both allow"
                         : "both backends run at Box2D's own step"},
      {"reference_dt_ceiling", kCompareReferenceMaxDt},
      {"reference_degraded", ts.dt > kCompareReferenceMaxDt},
      {"reference_warnings", *in.reference_warnings},
  };
}

// The sample times both backends' states stand for, and how far off they lie.
nlohmann::ordered_json sample_times_json(const ReportInput& in) {
  double off_r = 0, off_b = 0, between = 0;
  for (const Sample& x : in.log->samples) {
    off_r = std::max(off_r, std::abs(x.t_ref - x.t));
    off_b = std::max(off_b, std::abs(x.t_b2d - x.t));
    between = std::max(between, std::abs(x.t_ref - x.t_b2d));
  }
  const bool one = in.steps->one_noise_history();
  return {
      {"interval", in.sample_interval},
      {"rule", one ? "every max(1, steps_of(run.series_interval, dt)) steps of the common step dt, and at the end: "
                     "both backends at the same steps, t = step x dt"
                   : "t_k = k x run.series_interval, and the end (run.duration); each backend at its step "
                     "steps_of(t_k, dt) = round(t_k / dt), within dt / 2 of t_k"},
      {"max_offset_reference", off_r},
      {"max_offset_box2d", off_b},
      {"max_offset_between_backends", between},
      {"offset_note", "(s): |step x dt - t| over the samples of compare.csv, whose column t is the nominal t"},
  };
}

nlohmann::ordered_json decorrelation_json(const ReportInput& in) {
  const SampleLog& log = *in.log;
  if (!in.steps->one_noise_history()) {
    nlohmann::ordered_json j = {
        {"meaningful", false},
        {"note", "the backends run at different steps, and the noise is keyed by (seed, step, disc): they feel "
                 "different noise from the first step on, so the per-disc position difference (compare.csv "
                 "dr_mean_Db, dr_max_Db) measures two independent noise histories, not the backends' dynamics; "
                 "it grows at once and no decorrelation time is defined. trayseg compare --same-step runs both "
                 "at one step for that"},
    };
    if (!log.samples.empty()) {
      j["dr_mean_Db_at_end"] = log.samples.back().dr_mean;
      j["dr_max_Db_at_end"] = log.samples.back().dr_max;
    }
    return j;
  }
  nlohmann::ordered_json ms = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < log.milestones.size(); ++k)
    ms[exact_number(log.milestones[k])] = num(log.milestone_t[k]);
  nlohmann::ordered_json j = {
      {"meaningful", true},
      {"definition", "first sample time at which the mean over discs of |r_reference - r_box2d| "
                     "(minimum image in x) exceeds threshold_Db x D_b; resolution: one sample interval"},
      {"threshold_Db", log.threshold},
      {"reached", std::isfinite(log.t_decor)},
      {"time", num(log.t_decor)},
      {"first_time_above_Db", ms},
  };
  if (!log.samples.empty()) {
    j["dr_at_t0_Db"] = {{"mean", log.samples.front().dr_mean}, {"max", log.samples.front().dr_max}};
    j["dr_at_t0_note"] = "both backends start from one state; Box2D keeps positions relative to the "
                         "tray centre (x - Lx/2) and adds Lx/2 back in read_state, which rounds a few "
                         "discs by up to one unit in the last place of Lx/2 (~1e-15 cm)";
    j["dr_mean_Db_at_end"] = log.samples.back().dr_mean;
    j["dr_max_Db_at_end"] = log.samples.back().dr_max;
  }
  return j;
}

// Averages from the decorrelation time on (the second half without one).
nlohmann::ordered_json statistics_json(const ReportInput& in) {
  const std::vector<Sample>& S = in.log->samples;
  std::size_t from = 0;
  std::string rule;
  if (!in.steps->one_noise_history()) {
    while (from < S.size() && S[from].t < 0.5 * in.simulated_time) ++from;
    rule = "the second half of the run (two noise histories: no decorrelation time)";
  } else if (std::isfinite(in.log->t_decor)) {
    while (from < S.size() && S[from].t < in.log->t_decor) ++from;
    rule = "from the decorrelation time to the end";
  } else {
    while (from < S.size() && S[from].t < 0.5 * in.simulated_time) ++from;
    rule = "decorrelation not reached: the second half of the run";
  }
  nlohmann::ordered_json st;
  st["window"] = {{"rule", rule},
                  {"from", from < S.size() ? num(S[from].t) : nlohmann::ordered_json()},
                  {"to", S.empty() ? nlohmann::ordered_json() : num(S.back().t)},
                  {"samples", S.size() - std::min(from, S.size())}};
  st["kT_big"] = stat_block(S, from, [](const Obs& x) { return x.kT_big; });
  st["kT_small"] = stat_block(S, from, [](const Obs& x) { return x.kT_small; });
  st["kT_ratio"] = stat_block(S, from, [](const Obs& x) { return x.kT_ratio; });
  st["order"] = stat_block(S, from, [](const Obs& x) { return x.order; });
  st["m_star"] = stat_block(S, from, [](const Obs& x) { return double(x.m_star); });
  st["m_star_mode"] = {{"reference", mode_of(S, from, false)}, {"box2d", mode_of(S, from, true)}};
  st["Sx_peak"] = stat_block(S, from, [](const Obs& x) { return x.Sx_peak; });
  st["Sy_peak"] = stat_block(S, from, [](const Obs& x) { return x.Sy_peak; });
  st["noise_only_kT_ratio"] = in.scenario->small.drag / in.scenario->big.drag;
  st["note"] = "time averages over the samples of the window (finite values only); sd = spread of the "
               "samples (they are correlated: not a standard error); difference = box2d - reference";
  return st;
}

nlohmann::ordered_json backends_json(const ReportInput& in) {
  const double n = double(in.init->size());
  auto common = [&](const Simulation& sim) {
    const double w = sim.wall_seconds();
    return nlohmann::ordered_json{{"wall_time", w},
                                  {"particle_steps_per_second", w > 0 ? double(sim.step()) * n / w : 0.0},
                                  {"threads", 1},
                                  {"model_dt", sim.model().dt},
                                  {"steps", sim.step()}};
  };
  nlohmann::ordered_json be;
  be["reference"] = common(*in.ref);
  be["reference"]["skin"] = in.reference_skin;
  const Box2DStats bs = box2d_stats(in.b2d->backend());
  nlohmann::ordered_json b = common(*in.b2d);
  b["velocity_iterations"] = in.box2d.velocity_iterations;
  b["position_iterations"] = in.box2d.position_iterations;
  b["substeps"] = in.box2d.substeps;
  b["warm_starting"] = in.box2d.warm_starting;
  b["continuous"] = in.box2d.continuous;
  b["double_positions"] = in.box2d.double_positions;
  b["wraps"] = bs.wraps;
  b["clamped"] = bs.clamped;
  b["resyncs"] = bs.resyncs;
  b["outside"] = bs.outside;
  be["box2d"] = b;
  return be;
}

// A gnuplot string: single quotes, a quote inside doubled.
std::string gp_string(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

}  // namespace

Obs observe(const DiscState& d, const Model& m, const SegregationOptions& seg) {
  Obs o;
  const auto k = species_kinetics(d, m);
  o.kT_big = k[0].kT;
  o.kT_small = k[1].kT;
  o.kT_ratio = o.kT_small > 0 ? o.kT_big / o.kT_small : kNaN;
  o.order = segregation_order(d, m.Lx, m.Ly, seg).order;
  const StructureFactor f = big_structure_factor(d, m.Lx, m.Ly);
  o.m_star = f.m_star;
  o.Sx_peak = f.Sx_peak;
  o.Sy_peak = f.Sy_peak;
  return o;
}

std::string csv_header() {
  std::string h = "t,dr_mean_Db,dr_max_Db";
  for (const char* b : {"reference", "box2d"})
    for (const char* q : {"kT_big", "kT_small", "kT_ratio", "order", "m_star", "Sx_peak", "Sy_peak"})
      h += std::string(",") + q + "_" + b;
  return h + "\n";
}

std::string csv_row(const Sample& x) {
  std::string r = csv_number(x.t) + "," + csv_number(x.dr_mean) + "," + csv_number(x.dr_max);
  for (const Obs* ob : {&x.ref, &x.b2d})
    r += "," + csv_number(ob->kT_big) + "," + csv_number(ob->kT_small) + "," + csv_number(ob->kT_ratio) + "," +
         csv_number(ob->order) + "," + std::to_string(ob->m_star) + "," + csv_number(ob->Sx_peak) + "," +
         csv_number(ob->Sy_peak);
  return r + "\n";
}

SampleLog::SampleLog(double threshold_Db) : threshold(threshold_Db), milestone_t(milestones.size(), kNaN) {}

void SampleLog::add(const Sample& x) {
  for (std::size_t k = 0; k < milestones.size(); ++k)
    if (std::isnan(milestone_t[k]) && x.dr_mean > milestones[k]) milestone_t[k] = x.t;
  if (std::isnan(t_decor) && x.dr_mean > threshold) t_decor = x.t;
  samples.push_back(x);
}

nlohmann::ordered_json compare_report(const ReportInput& in) {
  const Scenario& s = *in.scenario;
  const DiscState& init = *in.init;
  const Ending& e = *in.ending;
  nlohmann::ordered_json j;
  j["scenario"] = s.source;
  j["overrides"] = in.options->overrides;
  const bool one = in.steps->one_noise_history();
  j["mode"] = in.steps->same_step ? "same_step" : "own_steps";
  j["mode_note"] = std::string(in.steps->same_step
                                   ? "--same-step: both backends at one step (Box2D's, capped by the reference's "
                                     "stability), one noise history: the position difference measures the dynamics"
                                   : "own steps (the default): the reference at its run.dt (at most the " +
                                         exact_number(kCompareReferenceMaxDt) +
                                         " s ceiling), Box2D at its own step, compared at common sample times") +
                   (one ? "" : "; two noise histories: the statistics compare, the trajectories do not");
  j["noise_histories"] = one ? 1 : 2;
  j["status"] = e.status == 0 ? "completed" : e.signal != 0 ? "interrupted" : "failed";
  if (!e.failure.empty()) {
    j["failure"] = e.failure;
    j["failure_details"] = e.failure_j;
  }
  if (e.status != 0)
    j["outputs_note"] = "partial: compare.csv ends at t = " + format_number(in.simulated_time) + " s of " +
                        format_number(s.duration) + " s";
  j["discs"] = init.size();
  j["count_big"] = std::count(init.species.begin(), init.species.end(), 0);
  j["count_small"] = std::count(init.species.begin(), init.species.end(), 1);
  j["seed"] = s.seed;
  j["D_b"] = s.big.diameter;
  j["duration"] = s.duration;
  j["simulated_time"] = in.simulated_time;
  j["sample_interval"] = in.sample_interval;
  j["sample_times"] = sample_times_json(in);
  j["time_step"] = time_step_json(in);
  j["decorrelation"] = decorrelation_json(in);
  j["statistics"] = statistics_json(in);
  j["backends"] = backends_json(in);
  j["wall_time"] = in.wall;
  j["init_wall_time"] = in.init_wall;
  j["render_wall_time"] = in.render_wall;
  j["analysis_wall_time"] = in.analysis_wall;
  j["outputs"] = in.outputs;
  j["versions"] = versions_json();
  return j;
}

std::string figure_script(const FigureInput& f) {
  const std::string csv = "'compare.csv' skip 1";
  std::ostringstream g;
  g << "# compare.png from compare.csv (trayseg compare); redraw with: gnuplot compare.gp\n"
       "set terminal pngcairo size 1200,1380 font 'sans,11' noenhanced\n"
       "set output 'compare.png'\n"
       "set datafile separator ','\n"
       "set multiplot layout 4,1 title "
    << gp_string(f.heading)
    << "\n"
       "set grid\n"
       "set key top right opaque box\n"
       "set lmargin 12\n"
       "set xrange [0:"
    << exact_number(f.duration > 0 ? f.duration : 1) << "]\n";
  if (f.one_noise_history && std::isfinite(f.t_decor))
    g << "set arrow 1 from " << exact_number(f.t_decor) << ", graph 0 to " << exact_number(f.t_decor)
      << ", graph 1 nohead dt 2 lw 2 lc rgb '#009E73'\n";
  // 1. Position difference, log y.
  g << (f.one_noise_history
            ? "set title 'Position difference reference - Box2D, per disc (minimum image in x)'\n"
            : "set title 'Position difference reference - Box2D, per disc: different steps, so different noise "
              "(no measure of the dynamics)'\n")
    << "set logscale y\n"
       "set format y '1e%L'\n"
       "set ylabel '|dr| / D_b'\n";
  if (f.one_noise_history && std::isfinite(f.t_decor))
    g << "set label 1 " << gp_string("decorrelated " + format_number(f.t_decor, "%.3g") + " s") << " at "
      << exact_number(f.t_decor) << ", graph 0.9 offset 0.5,0 tc rgb '#009E73'\n";
  g << "plot " << csv << " using 1:2 with lines lw 2 lc rgb 'black' title 'mean over discs', \\\n"
    << "     " << csv << " using 1:3 with lines lw 2 lc rgb '#56B4E9' title 'max over discs'";
  if (f.one_noise_history)
    g << ", \\\n     " << exact_number(f.threshold) << " with lines dt 2 lc rgb '#999999' title "
      << gp_string("threshold " + exact_number(f.threshold) + " D_b");
  g << "\n"
    << "unset logscale y\n"
       "set format y '%g'\n"
       "unset label 1\n";
  // 2.-4. Both backends: reference columns 4-10, Box2D 11-17.
  auto panel = [&](const std::string& title, const std::string& ylabel, int col, const std::string& style,
                   const std::string& extra) {
    g << "set title " << gp_string(title) << "\nset ylabel " << gp_string(ylabel) << "\n"
      << "plot " << csv << " using 1:" << col << " with " << style << " lw 2 lc rgb '#0072B2' title 'reference', \\\n"
      << "     " << csv << " using 1:" << col + 7 << " with " << style
      << " lw 2 dt 2 lc rgb '#D55E00' title 'Box2D'" << extra << "\n";
  };
  panel("Temperature ratio kT_big / kT_small", "kT_b / kT_s", 6, "lines",
        ", \\\n     " + exact_number(f.kT_noise_ratio) + " with lines dt 3 lc rgb '#999999' title 'noise only: mu_s / mu_b'");
  panel("Segregation order parameter (0 mixed, 1 segregated)", "order", 7, "lines", "");
  g << "set xlabel 't (s)'\n";
  g << "set ytics 1\nset offsets 0, 0, 0.5, 0.5\n";
  panel("Stripe-pair count m* (peak of S_x of the big discs)", "m*", 8, "linespoints pt 7 ps 0.6", "");
  g << "unset multiplot\n";
  return g.str();
}

}  // namespace trayseg::compare_detail
