#include "physics/reference/reference_backend.hpp"
#include "app/studies/accuracy.hpp"

#include "app/util/format.hpp"
#include "app/driver/guard.hpp"
#include "app/setup/initial_state.hpp"
#include "app/studies/lammps_peer.hpp"
#include "physics/analysis/moments.hpp"
#include "physics/analysis/observables.hpp"
#include "app/util/parallel.hpp"
#include "render/plot.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/run_observers.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/summary.hpp"
#include "app/setup/initial_state.hpp"
#include "app/io/scenario.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>

namespace trayseg::accuracy {

namespace fs = std::filesystem;

namespace {

const char* kSpeciesName[] = {"big", "small"};
const TrayDrive kPaperDrive{1.2, 12.0};  // A (cm), nu (Hz): physics.md


// The paper's model for isolated tests: no drive, no noise and no drag
// (drag 1e-300 g/s: tau -> infinity), so collisions are the contact law alone.
Model isolated_model(double dt) {
  Model m;
  m.dt = dt;
  m.drive = TrayDrive{0.0, 0.0};
  m.Gamma = 0.0;
  for (auto& s : m.species) s.drag = 1e-300;
  return m;
}

std::string fmt(double v, const char* f = "%.6g") { return format_number(v, f); }

double wrap_angle(double a) { return std::remainder(a, 2 * kPi); }

// Relative difference |a - b| / |b|; NaN if either is NaN or b = 0.
double rel(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || b == 0) return kNaN;
  return std::fabs(a - b) / std::fabs(b);
}

// max that keeps NaN: an observable with one unmeasurable case is unmeasured.
void fold_max(double& acc, double v) {
  if (std::isnan(v) || std::isnan(acc)) acc = kNaN;
  else acc = std::max(acc, v);
}

}  // namespace

double case_diameter(int species) { return species == 0 ? 1.0 : 0.7; }  // cm

void push_case_disc(DiscState& d, int species, double x, double y, double vx, double vy) {
  d.x.push_back(x); d.y.push_back(y); d.vx.push_back(vx); d.vy.push_back(vy);
  d.diameter.push_back(case_diameter(species));
  d.species.push_back(std::uint8_t(species));
  d.fixed.push_back(0);
}

std::string Setting::label() const {
  std::string s = backend + " dt=" + fmt(dt, "%g");
  if (velocity_iterations > 0) s += " it=" + std::to_string(velocity_iterations);
  if (substeps > 0) s += " sub=" + std::to_string(substeps);
  return s;
}

std::unique_ptr<Backend> make_setting_backend(const Setting& s, Model m, const DiscState& init) {
  m.dt = s.dt;
  if (s.backend == "reference") return make_reference_backend(m, init, ReferenceOptions{});
  if (s.backend == "box2d") {
    Box2DOptions b;  // the other settings keep the backend's defaults (box2d_backend.hpp)
    if (s.velocity_iterations > 0) b.velocity_iterations = s.velocity_iterations;
    if (s.substeps > 0) b.substeps = s.substeps;
    return make_box2d_backend(m, init, b);
  }
  throw std::invalid_argument("accuracy: no in-process backend '" + s.backend + "' (LAMMPS rows run as decks: lammps_peer.hpp)");
}

// ---- deterministic ----------------------------------------------------------

std::string CollisionCase::name() const {
  return std::string(kSpeciesName[a]) + "-" + (b < 0 ? "wall" : kSpeciesName[b]) + "@" + fmt(speed, "%g");
}

std::vector<CollisionCase> collision_cases() {
  std::vector<CollisionCase> c;
  const int pairs[5][2] = {{0, 0}, {0, 1}, {1, 1}, {0, -1}, {1, -1}};
  for (const auto& p : pairs)
    for (double v : {0.1, 1.0, 10.0, 100.0, 200.0}) c.push_back({p[0], p[1], v});
  return c;
}

Collision measure_collision(const Setting& s, const CollisionCase& c) {
  const Model m = isolated_model(s.dt);
  const double gap = 0.01;  // cm between the surfaces at the start
  const double Da = case_diameter(c.a), Db = c.b < 0 ? 0 : case_diameter(c.b);
  DiscState d;
  if (c.b < 0) {
    push_case_disc(d, c.a, 20.0, Da / 2 + gap, 0.0, -c.speed);
  } else {  // equal and opposite momenta
    const double Ma = m.species[c.a].mass, Mb = m.species[c.b].mass;
    push_case_disc(d, c.a, 20.0 - Da / 2 - gap / 2, 10.0, c.speed * Mb / (Ma + Mb), 0.0);
    push_case_disc(d, c.b, 20.0 + Db / 2 + gap / 2, 10.0, -c.speed * Ma / (Ma + Mb), 0.0);
  }
  auto b = make_setting_backend(s, m, d);
  DiscState st;
  auto overlap = [&]() {
    b->read_state(st);
    return c.b < 0 ? Da / 2 - st.y[0] : (Da + Db) / 2 - std::fabs(st.x[1] - st.x[0]);
  };
  const double tc_law = (c.b < 0 ? m.wall(c.a) : m.pair(c.a, c.b)).contact_time;
  const std::uint64_t max_steps = std::uint64_t((gap / c.speed + 20 * tc_law) / s.dt) + 100;
  double prev = overlap(), t_in = -1, t_out = -1;
  bool touched = false;
  std::uint64_t k = 0;
  for (; k < max_steps; ++k) {
    b->advance(1);
    const double now = overlap(), t = b->time();
    if (prev <= 0 && now > 0) { t_in = t - s.dt * now / (now - prev); touched = true; }
    if (prev > 0 && now <= 0 && touched) { t_out = t - s.dt * now / (now - prev); break; }
    // An impulse solver (Box2D) may reverse the velocities without the
    // reported state ever overlapping: an instantaneous contact, t_c = 0.
    const double separating = c.b < 0 ? st.vy[0] : st.vx[1] - st.vx[0];
    if (!touched && separating > 0) { t_in = t_out = t; break; }
    prev = now;
  }
  Collision r;
  if (t_out < 0) return r;  // never separated within 20 contact times
  b->advance(5);
  b->read_state(st);
  r.e = c.b < 0 ? st.vy[0] / c.speed : (st.vx[1] - st.vx[0]) / c.speed;
  r.tc = t_out - t_in;
  return r;
}

Sinusoid fit_sinusoid(const std::vector<double>& t, const std::vector<double>& y, double w) {
  Eigen::MatrixXd A(t.size(), 3);
  Eigen::VectorXd b(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    A(Eigen::Index(k), 0) = std::sin(w * t[k]);
    A(Eigen::Index(k), 1) = std::cos(w * t[k]);
    A(Eigen::Index(k), 2) = 1.0;
    b(Eigen::Index(k)) = y[k];
  }
  const Eigen::Vector3d p = A.colPivHouseholderQr().solve(b);
  // a sin + b cos = U sin(wt - lag): a = U cos(lag), b = -U sin(lag)
  return {std::hypot(p(0), p(1)), std::atan2(-p(1), p(0))};
}

FreeDisc measure_free_disc(const Setting& s, int species, int periods) {
  Model m;  // the paper's drive (A = 1.2 cm, nu = 12 Hz), no noise
  m.drive = kPaperDrive;
  m.Gamma = 0.0;
  m.dt = s.dt;
  const double tau = m.species[species].mass / m.species[species].drag;
  const FreeResponse u = free_response(m.drive, tau);
  const double w = u.omega;
  // Steady trajectory (eq. 5): v = U sin(wt - lag), x = x0 - U/w cos(wt - lag).
  DiscState d;
  push_case_disc(d, species, 20.0 - u.velocity_amplitude / w * std::cos(-u.lag), 10.0, u.velocity(0.0), 0.0);
  auto b = make_setting_backend(s, m, d);
  const double period = 1.0 / m.drive.frequency;
  const std::uint64_t total = std::uint64_t(std::llround(periods * period / s.dt));
  const std::uint64_t every = std::max<std::uint64_t>(1, total / (400 * std::uint64_t(periods)));
  std::vector<double> t, vx, x;
  DiscState st;
  double unwrap = 0, prev = 0;
  for (std::uint64_t n = 0; n < total; n += every) {
    b->advance(every);
    b->read_state(st);
    if (!t.empty() && st.x[0] - prev > m.Lx / 2) unwrap -= m.Lx;
    if (!t.empty() && st.x[0] - prev < -m.Lx / 2) unwrap += m.Lx;
    prev = st.x[0];
    t.push_back(b->time());
    vx.push_back(st.vx[0]);
    x.push_back(st.x[0] + unwrap);
  }
  const Sinusoid fv = fit_sinusoid(t, vx, w), fx = fit_sinusoid(t, x, w);
  return {fv.amplitude, fv.lag, fx.amplitude, fx.lag};
}

std::string ChainCase::name() const { return std::string("chain-") + kSpeciesName[species]; }
std::vector<ChainCase> chain_cases() { return {{0}, {1}}; }

std::array<double, 3> measure_chain(const Setting& s, const ChainCase& c) {
  const Model m = isolated_model(s.dt);
  const double D = case_diameter(c.species), v = 10.0, gap = 0.01;  // cm, cm/s, cm
  DiscState d;
  push_case_disc(d, c.species, 20.0 - D - gap, 10.0, v, 0.0);  // striker
  push_case_disc(d, c.species, 20.0, 10.0, 0.0, 0.0);          // two touching discs
  push_case_disc(d, c.species, 20.0 + D, 10.0, 0.0, 0.0);
  auto b = make_setting_backend(s, m, d);
  // Approach, then 20 pair contact times: the chain has separated long before.
  const double t_end = gap / v + 20 * m.pair(c.species, c.species).contact_time;
  b->advance(std::uint64_t(std::ceil(t_end / s.dt)));
  DiscState st;
  b->read_state(st);
  return {st.vx[0] / v, st.vx[1] / v, st.vx[2] / v};
}

Deterministic measure_deterministic(const Setting& s) {
  Deterministic r;
  for (int sp = 0; sp < kSpeciesCount; ++sp) r.free[std::size_t(sp)] = measure_free_disc(s, sp);
  for (const auto& c : collision_cases()) r.collisions.push_back(measure_collision(s, c));
  for (const auto& c : chain_cases()) r.chains.push_back(measure_chain(s, c));
  return r;
}

// ---- statistical ------------------------------------------------------------

StatRun measure_stat_run(const Setting& s, const Model& scene, const DiscState& init,
                         const StatOptions& o) {
  Model m = scene;
  m.dt = s.dt;
  StatRun r;
  auto b = make_setting_backend(s, m, init);
  const auto steps = [&](double t) { return std::max<std::uint64_t>(1, std::uint64_t(std::llround(t / s.dt))); };
  const GuardLimits limits = guard_limits(0.0);
  DiscState st;
  auto healthy = [&]() {
    b->read_state(st);
    if (auto trip = check_state(st, m, b->name(), limits)) {
      r.ok = false;
      r.failure = describe(*trip, st, b->step_count(), b->time(), b->name());
    }
    return r.ok;
  };
  b->advance(steps(o.equilibrate));
  if (!healthy()) return r;
  b->take_diagnostics();
  const std::uint64_t end = steps(o.duration), every = steps(o.sample_interval);
  int samples = 0;
  std::array<double, kSpeciesCount> kT{};
  while (b->step_count() + every <= end) {
    b->advance(every);
    if (!healthy()) return r;
    const auto k = species_kinetics(st, m);
    for (int sp = 0; sp < kSpeciesCount; ++sp) kT[std::size_t(sp)] += k[std::size_t(sp)].kT;
    r.gr.add(big_pair_correlation(st, m.Lx, m.Ly));
    ++samples;
  }
  const Diagnostics dg = b->take_diagnostics();
  if (samples == 0) {
    r.ok = false;
    r.failure = "no sample between equilibrate and duration";
    return r;
  }
  for (int sp = 0; sp < kSpeciesCount; ++sp) r.kT[std::size_t(sp)] = kT[std::size_t(sp)] / samples;
  r.pressure = (dg.wall_force_bottom + dg.wall_force_top) / (2 * m.Lx);
  return r;
}

Statistical ensemble(const std::vector<StatRun>& runs) {
  Statistical e;
  std::vector<const StatRun*> ok;
  for (const auto& r : runs) (r.ok ? ok.push_back(&r) : void(++e.failed));
  e.runs = int(ok.size());
  if (ok.empty()) return e;
  auto mean_se = [&](auto get, double& mean, double& se) {
    std::vector<double> v;
    for (const auto* r : ok) v.push_back(get(*r));
    const Moments m = moments(v);
    mean = m.mean;
    se = m.sem;
  };
  for (int sp = 0; sp < kSpeciesCount; ++sp)
    mean_se([sp](const StatRun& r) { return r.kT[std::size_t(sp)]; }, e.kT[std::size_t(sp)], e.kT_se[std::size_t(sp)]);
  mean_se([](const StatRun& r) { return r.pressure; }, e.pressure, e.pressure_se);
  const std::size_t bins = ok.front()->gr.g.size();
  e.r = ok.front()->gr.r;
  e.g.assign(bins, 0.0);
  e.g_se.assign(bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k) {
    double m = 0, se = 0;
    mean_se([k](const StatRun& r) { return k < r.gr.g.size() && std::isfinite(r.gr.g[k]) ? r.gr.g[k] : 0.0; }, m, se);
    e.g[k] = m;
    e.g_se[k] = se;
  }
  return e;
}

// ---- segregation after a fixed time ------------------------------------------

Setting parse_setting(const std::string& spec) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--segregation " + spec + ": " + why +
                                 "; allowed: reference:DT or box2d:DT:ITERATIONS:SUBSTEPS (DT in s), "
                                 "e.g. reference:6e-6 box2d:1e-3:8:1");
  };
  std::vector<std::string> part;
  std::size_t from = 0;
  for (std::size_t at; (at = spec.find(':', from)) != std::string::npos; from = at + 1) part.push_back(spec.substr(from, at - from));
  part.push_back(spec.substr(from));
  auto number = [&](const std::string& t, const char* what) {
    std::size_t used = 0;
    double v = kNaN;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (t.empty() || used != t.size() || !std::isfinite(v)) throw bad(std::string("'") + t + "' is not a number (" + what + ")");
    return v;
  };
  auto count = [&](const std::string& t, const char* what) {
    const double v = number(t, what);
    if (v != std::floor(v) || v < 1 || v > 100) throw bad(std::string(what) + " " + t + " is not a whole number in 1..100");
    return int(v);
  };
  Setting s;
  s.backend = part[0];
  if (s.backend == "reference" && part.size() == 2) {
    s.dt = number(part[1], "dt");
  } else if (s.backend == "box2d" && part.size() == 4) {
    s.dt = number(part[1], "dt");
    s.velocity_iterations = count(part[2], "velocity iterations");
    s.substeps = count(part[3], "sub-steps");
  } else if (s.backend == "lammps") {
    throw bad("LAMMPS rows run as exported decks; their segregation is not measured");
  } else {
    throw bad("not a setting");
  }
  if (!(s.dt > 0)) throw bad("dt must be > 0 (s)");
  return s;
}

SegregationRun measure_segregation_run(const Setting& s, const Model& scene, const DiscState& init, double duration) {
  Model m = scene;
  m.dt = s.dt;
  SegregationRun r;
  const auto t0 = std::chrono::steady_clock::now();
  auto b = make_setting_backend(s, m, init);
  const std::uint64_t end = std::max<std::uint64_t>(1, std::uint64_t(std::llround(duration / s.dt)));
  const std::uint64_t chunk = std::max<std::uint64_t>(1, std::uint64_t(std::llround(1.0 / s.dt)));  // 1 s of tray time
  const GuardLimits limits = guard_limits(0.0);
  DiscState st;
  while (b->step_count() < end) {  // checked every simulated second: a blow-up stops the run early
    b->advance(std::min(chunk, end - b->step_count()));
    b->read_state(st);
    if (auto trip = check_state(st, m, b->name(), limits)) {
      r.ok = false;
      r.failure = describe(*trip, st, b->step_count(), b->time(), b->name());
      return r;
    }
  }
  r.order = segregation_order(st, m.Lx, m.Ly).order;
  r.m_star = stripe_pattern(big_structure_factor(st, m.Lx, m.Ly), m.Lx).m_star;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

SegregationEnsemble segregation_ensemble(const std::vector<SegregationRun>& runs) {
  SegregationEnsemble e;
  std::vector<double> order, mstar, wall;
  for (const auto& r : runs) {
    if (!r.ok) {
      ++e.failed;
      continue;
    }
    order.push_back(r.order);
    mstar.push_back(double(r.m_star));
    wall.push_back(r.wall_s);
  }
  e.wall_s = moments(wall).mean;
  e.runs = int(order.size());
  const Moments o = moments(order), ms = moments(mstar);
  e.order = o.mean;
  e.order_se = o.sem;
  e.m_star = ms.mean;
  e.m_star_se = ms.sem;
  return e;
}

// ---- cost -------------------------------------------------------------------

Cost measure_cost(const Setting& s, const Model& scene, const DiscState& warm, double seconds) {
  using clock = std::chrono::steady_clock;
  Model m = scene;
  m.dt = s.dt;
  auto b = make_setting_backend(s, m, warm);
  std::size_t moving = 0;
  for (auto f : warm.fixed) moving += f ? 0 : 1;
  // Calibrate: double the step count until a run takes 5% of the budget.
  std::uint64_t k = 8;
  double w = 0;
  for (;;) {
    const auto t0 = clock::now();
    b->advance(k);
    w = std::chrono::duration<double>(clock::now() - t0).count();
    if (w > 0.05 * seconds || k > (1ull << 30)) break;
    k *= 2;
  }
  const std::uint64_t steps = std::max<std::uint64_t>(k, std::uint64_t(double(k) * seconds / std::max(w, 1e-9)));
  const auto t0 = clock::now();
  b->advance(steps);
  w = std::chrono::duration<double>(clock::now() - t0).count();
  Cost c;
  c.particle_steps_per_s = double(steps) * double(moving) / w;
  c.wall_per_sim_s = w / (double(steps) * s.dt);
  DiscState st;
  b->read_state(st);
  c.stable = !check_state(st, m, b->name(), guard_limits(0.0)).has_value();
  return c;
}

// ---- errors -------------------------------------------------------------------

const char* observable_name(int o) {
  static const char* n[] = {"free_amplitude", "free_phase",  "restitution",       "contact_time",
                            "chain",          "kT_big",      "kT_small",          "wall_pressure",
                            "gr_distance",    "segregation_order", "stripe_count"};
  static_assert(sizeof n / sizeof n[0] == kObservableCount);
  return o >= 0 && o < kObservableCount ? n[o] : "?";
}

bool measured_at_chosen_settings(int o) { return o == kSegregationOrder || o == kStripeCount; }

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
  t[kStripeCount] = 0.5;      // stripe pairs: half a pair on average
  return t;
}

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
  if (!d.collisions.empty() && d.collisions.size() == r.collisions.size()) {
    double e = 0, tc = 0;
    for (std::size_t i = 0; i < d.collisions.size(); ++i) {
      fold_max(e, rel(d.collisions[i].e, r.collisions[i].e));
      fold_max(tc, rel(d.collisions[i].tc, r.collisions[i].tc));
    }
    row.error[kRestitution] = e;
    row.error[kContactTime] = tc;
  }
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
    row.error[kSegregationOrder] = row.error[kStripeCount] = std::numeric_limits<double>::infinity();
  } else if (seg_base && m.seg && seg_base->seg && m.seg->runs > 0 && seg_base->seg->runs > 0) {
    const SegregationEnsemble &s = *m.seg, &q = *seg_base->seg;
    auto bar = [](double a, double b) { return std::hypot(std::isfinite(a) ? a : 0.0, std::isfinite(b) ? b : 0.0); };
    row.error[kSegregationOrder] = std::fabs(s.order - q.order);
    row.error_bar[kSegregationOrder] = bar(s.order_se, q.order_se);
    row.error[kStripeCount] = std::fabs(s.m_star - q.m_star);
    row.error_bar[kStripeCount] = bar(s.m_star_se, q.m_star_se);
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

Recommendation recommend(const std::vector<AccuracyRow>& rows, const std::string& backend,
                         const std::array<double, kObservableCount>& tol) {
  Recommendation best;
  std::size_t best_fails = 0;
  // Observables no row of the backend measured (e.g. --no-statistical) are not judged.
  std::array<bool, kObservableCount> measured{};
  for (const auto& r : rows)
    if (r.setting.backend == backend)
      for (int o = 0; o < kObservableCount; ++o) measured[std::size_t(o)] = measured[std::size_t(o)] || std::isfinite(r.error[std::size_t(o)]);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.setting.backend != backend || !r.cost.stable || !std::isfinite(r.cost.wall_per_sim_s)) continue;
    std::vector<int> failed;
    for (int o = 0; o < kObservableCount; ++o) {
      const double e = r.error[std::size_t(o)];
      if (measured_at_chosen_settings(o) && std::isnan(e)) continue;
      if (measured[std::size_t(o)] && !(e <= tol[std::size_t(o)])) failed.push_back(o);
    }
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

std::string csv_num(double v) { return std::isfinite(v) ? fmt(v, "%.8g") : std::string(""); }

void write_measurements(const fs::path& file, const std::vector<Measurement>& ms) {
  std::ofstream f(file);
  f << "setting,quantity,value,unit\n";
  const auto cases = collision_cases();
  const auto chains = chain_cases();
  for (const auto& m : ms) {
    const std::string l = "\"" + m.setting.label() + "\",";
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      const auto& fd = m.det.free[std::size_t(sp)];
      const std::string p = std::string("free-") + kSpeciesName[sp];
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
