// `trayseg accuracy`: errors against the converged reference, Pareto fronts
// and the recommendation.
#include "app/studies/accuracy_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trayseg::accuracy {

using namespace detail;

// ---- errors -------------------------------------------------------------------

const char* observable_name(int o) {
  static const char* n[] = {"free_amplitude", "free_phase",  "restitution",       "contact_time",
                            "chain",          "kT_big",      "kT_small",          "wall_pressure",
                            "gr_distance",    "segregation_order", "segregation_order_cg", "stripe_count",
                            "stripe_count_rs"};
  static_assert(sizeof n / sizeof n[0] == kObservableCount);
  return o >= 0 && o < kObservableCount ? n[o] : "?";
}

const char* group_name(int g) {
  static const char* n[] = {"contact", "statistical", "segregation"};
  static_assert(sizeof n / sizeof n[0] == kGroupCount);
  return g >= 0 && g < kGroupCount ? n[g] : "?";
}

int group_of(int o) {
  if (o <= kChain) return kContactGroup;
  if (o <= kGrDistance) return kStatisticalGroup;
  return kSegregationGroup;
}

bool measured_at_chosen_settings(int o) { return group_of(o) == kSegregationGroup; }

std::array<double, kObservableCount> default_tolerances() {
  std::array<double, kObservableCount> t{};
  t[kFreeAmplitude] = 0.005;  // 0.5% of the amplitude
  t[kFreePhase] = 0.005;      // rad (0.29 deg)
  t[kRestitution] = 0.01;     // 1% of e
  t[kContactTime] = 0.01;     // 1% of t_c
  t[kChain] = 0.01;           // 1% of the impact speed
  t[kKTBig] = 0.03;           // 3% of kT
  t[kKTSmall] = 0.03;
  t[kWallPressure] = 0.05;    // 5% of the pressure
  t[kGrDistance] = 0.05;      // relative L2 distance between g(r) curves
  t[kSegregationOrder] = 0.02;  // order parameter (0 mixed, 1 segregated): about the sd of one run at 100 s
  // The same rule as the order's: about the sd of one run at 100 s (6 seeds at 2e-4 s: 0.049).
  t[kSegregationOrderCg] = 0.05;  // order_cg (0 random, 1 pure cells)
  t[kStripeCount] = 0.5;      // stripe pairs: half a pair on average (one run's sd: 0.5-0.75)
  // One pair: the real-space count spreads twice as wide as m* (6 seeds at 2e-4 s: sd 1.4, one
  // of them a uniform profile, 0 bands).
  t[kStripeCountRs] = 1.0;    // stripe pairs
  return t;
}

namespace {

// Restitution and contact time against the law: the worst case of the phase
// scans if there are, else of the one phase of each case.
void collision_errors(const Deterministic& d, double dt, AccuracyRow& row) {
  const auto cases = collision_cases();
  double e = 0, tc = 0, e_sum = 0, tc_sum = 0;
  if (!d.scans.empty() && d.scans.size() == cases.size()) {
    for (const PhaseScan& p : d.scans) {
      fold_max(e, p.e_worst);
      fold_max(tc, p.tc_worst);
      e_sum += p.e_mean;
      tc_sum += p.tc_mean;
    }
    row.phase_scanned = true;
  } else if (!d.collisions.empty() && d.collisions.size() == cases.size()) {
    const Model m = isolated_model(dt);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const double tc_law = (cases[i].b < 0 ? m.wall(cases[i].a) : m.pair(cases[i].a, cases[i].b)).contact_time;
      const double de = rel(d.collisions[i].e, m.restitution), dtc = rel(d.collisions[i].tc, tc_law);
      fold_max(e, de);
      fold_max(tc, dtc);
      e_sum += de;
      tc_sum += dtc;
    }
  } else {
    return;  // not measured
  }
  row.error[kRestitution] = e;
  row.error[kContactTime] = tc;
  row.restitution_mean = e_sum / double(cases.size());
  row.contact_time_mean = tc_sum / double(cases.size());
}

}  // namespace

AccuracyRow make_row(const Measurement& m, const Measurement& ref, const Measurement* seg_base) {
  AccuracyRow row;
  row.setting = m.setting;
  row.cost = m.cost;
  row.error.fill(kNaN);
  row.error_bar.fill(0.0);
  const Deterministic &d = m.det, &r = ref.det;
  {
    double amp = 0, phase = 0;
    for (std::size_t sp = 0; sp < kSpeciesCount; ++sp) {
      fold_max(amp, rel(d.free[sp].v_amp, r.free[sp].v_amp));
      fold_max(amp, rel(d.free[sp].x_amp, r.free[sp].x_amp));
      fold_max(phase, std::fabs(wrap_angle(d.free[sp].v_lag - r.free[sp].v_lag)));
      fold_max(phase, std::fabs(wrap_angle(d.free[sp].x_lag - r.free[sp].x_lag)));
    }
    row.error[kFreeAmplitude] = amp;
    row.error[kFreePhase] = phase;
  }
  collision_errors(d, m.setting.dt, row);
  if (!d.chains.empty() && d.chains.size() == r.chains.size()) {
    double c = 0;
    for (std::size_t i = 0; i < d.chains.size(); ++i)
      for (std::size_t j = 0; j < 3; ++j) {
        const double a = d.chains[i][j], b = r.chains[i][j];
        fold_max(c, std::isfinite(a) && std::isfinite(b) ? std::fabs(a - b) : kNaN);
      }
    row.error[kChain] = c;
  }
  if (m.stat && ref.stat && m.stat->runs > 0 && ref.stat->runs > 0) {
    const Statistical &s = *m.stat, &q = *ref.stat;
    auto scalar = [&](int o, double a, double sa, double b, double sb) {
      row.error[o] = rel(a, b);
      row.error_bar[o] = std::hypot(std::isfinite(sa) ? sa : 0.0, std::isfinite(sb) ? sb : 0.0) / std::fabs(b);
    };
    scalar(kKTBig, s.kT[0], s.kT_se[0], q.kT[0], q.kT_se[0]);
    scalar(kKTSmall, s.kT[1], s.kT_se[1], q.kT[1], q.kT_se[1]);
    scalar(kWallPressure, s.pressure, s.pressure_se, q.pressure, q.pressure_se);
    if (s.g.size() == q.g.size() && !q.g.empty()) {
      double num = 0, den = 0, noise = 0;
      for (std::size_t k = 0; k < q.g.size(); ++k) {
        num += (s.g[k] - q.g[k]) * (s.g[k] - q.g[k]);
        den += q.g[k] * q.g[k];
        const double a = std::isfinite(s.g_se[k]) ? s.g_se[k] : 0.0, b = std::isfinite(q.g_se[k]) ? q.g_se[k] : 0.0;
        noise += a * a + b * b;
      }
      row.error[kGrDistance] = den > 0 ? std::sqrt(num / den) : kNaN;
      row.error_bar[kGrDistance] = den > 0 ? std::sqrt(noise / den) : kNaN;
    }
  }
  if (m.seg && m.seg->failed > 0) {  // a run that blew up: the setting fails these observables
    for (int o : {kSegregationOrder, kSegregationOrderCg, kStripeCount, kStripeCountRs})
      row.error[std::size_t(o)] = std::numeric_limits<double>::infinity();
  } else if (seg_base && m.seg && seg_base->seg && m.seg->runs > 0 && seg_base->seg->runs > 0) {
    const SegregationEnsemble &s = *m.seg, &q = *seg_base->seg;
    auto diff = [&](int o, double a, double sa, double b, double sb) {
      row.error[std::size_t(o)] = std::fabs(a - b);
      row.error_bar[std::size_t(o)] = std::hypot(std::isfinite(sa) ? sa : 0.0, std::isfinite(sb) ? sb : 0.0);
    };
    diff(kSegregationOrder, s.order, s.order_se, q.order, q.order_se);
    diff(kSegregationOrderCg, s.order_cg, s.order_cg_se, q.order_cg, q.order_cg_se);
    diff(kStripeCount, s.m_star, s.m_star_se, q.m_star, q.m_star_se);
    diff(kStripeCountRs, s.stripes, s.stripes_se, q.stripes, q.stripes_se);
  }
  if (!m.cost.stable) row.error.fill(kNaN);  // an unstable setting has no meaningful error
  return row;
}

std::vector<bool> pareto_front(const std::vector<std::pair<double, double>>& p) {
  std::vector<bool> on(p.size(), false);
  auto finite = [](const std::pair<double, double>& a) { return std::isfinite(a.first) && std::isfinite(a.second); };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!finite(p[i])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < p.size() && !dominated; ++j) {
      if (j == i || !finite(p[j])) continue;
      dominated = p[j].first <= p[i].first && p[j].second <= p[i].second &&
                  (p[j].first < p[i].first || p[j].second < p[i].second);
    }
    on[i] = !dominated;
  }
  return on;
}

void mark_pareto(std::vector<AccuracyRow>& rows) {
  std::vector<std::string> backends;
  for (const auto& r : rows)
    if (std::find(backends.begin(), backends.end(), r.setting.backend) == backends.end()) backends.push_back(r.setting.backend);
  for (const auto& be : backends)
    for (int o = 0; o < kObservableCount; ++o) {
      std::vector<std::size_t> idx;
      std::vector<std::pair<double, double>> pts;
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (rows[i].setting.backend == be) {
          idx.push_back(i);
          pts.push_back({rows[i].cost.wall_per_sim_s, rows[i].error[std::size_t(o)]});
        }
      const auto on = pareto_front(pts);
      for (std::size_t k = 0; k < idx.size(); ++k) rows[idx[k]].pareto[std::size_t(o)] = on[k];
    }
}

double judged_error(const std::vector<AccuracyRow>& rows, std::size_t i, int o) {
  const AccuracyRow& r = rows[i];
  double e = r.error[std::size_t(o)];
  if (group_of(o) != kContactGroup) return e;
  for (const auto& q : rows)
    if (q.cost.stable && q.setting.backend == r.setting.backend && q.setting.velocity_iterations == r.setting.velocity_iterations &&
        q.setting.substeps == r.setting.substeps && q.setting.dt < r.setting.dt)
      fold_max(e, q.error[std::size_t(o)]);
  return e;
}

Recommendation recommend(const std::vector<AccuracyRow>& rows, const std::string& backend,
                         const std::array<double, kObservableCount>& tol, int group) {
  Recommendation best;
  std::size_t best_fails = 0;
  auto judged = [group](int o) { return group < 0 || group_of(o) == group; };
  // Observables no row of the backend measured (e.g. --no-statistical) are not judged.
  std::array<bool, kObservableCount> measured{};
  for (const auto& r : rows)
    if (r.setting.backend == backend)
      for (int o = 0; o < kObservableCount; ++o) measured[std::size_t(o)] = measured[std::size_t(o)] || std::isfinite(r.error[std::size_t(o)]);
  bool any = group < 0;  // a group none of whose observables was measured has no recommendation
  for (int o = 0; o < kObservableCount; ++o) any = any || (judged(o) && measured[std::size_t(o)]);
  if (!any) return best;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.setting.backend != backend || !r.cost.stable || !std::isfinite(r.cost.wall_per_sim_s)) continue;
    std::vector<int> failed;
    bool has_group = false;  // the row measured at least one judged observable of a chosen-settings group
    for (int o = 0; o < kObservableCount; ++o) {
      if (!judged(o)) continue;
      const double e = judged_error(rows, i, o);
      if (measured_at_chosen_settings(o) && std::isnan(e)) continue;
      has_group = has_group || measured_at_chosen_settings(o);
      if (measured[std::size_t(o)] && !(e <= tol[std::size_t(o)])) failed.push_back(o);
    }
    // The segregation group is judged only where it was measured: elsewhere nothing of it would fail.
    if (group == kSegregationGroup && !has_group) continue;
    const bool better = best.row < 0 || failed.size() < best_fails ||
                        (failed.size() == best_fails && r.cost.wall_per_sim_s < rows[std::size_t(best.row)].cost.wall_per_sim_s);
    if (better) {
      best.row = int(i);
      best.failed = failed;
      best_fails = failed.size();
    }
  }
  return best;
}

}  // namespace trayseg::accuracy
