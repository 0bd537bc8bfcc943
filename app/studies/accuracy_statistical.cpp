// `trayseg accuracy`: the runs on the scene, an ensemble per setting: the
// statistical observables (kT, wall pressure, g(r)) and the segregation
// after a fixed time.
#include "app/studies/accuracy_internal.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/guard.hpp"
#include "app/driver/simulation.hpp"
#include "app/studies/study_sampler.hpp"
#include "physics/analysis/moments.hpp"
#include "physics/analysis/observables.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace trayseg::accuracy {

using namespace detail;

// ---- statistical ------------------------------------------------------------

StatRun measure_stat_run(const Setting& s, const Model& scene, const DiscState& init, const StatOptions& o,
                         const GuardLimits& guard) {
  Model m = scene;
  m.dt = s.dt;
  StatRun r;
  Simulation sim(make_backend(backend_spec(s), m, init), study_options(guard));
  const auto steps = [&](double t) { return std::max<std::uint64_t>(1, sim.steps(t)); };
  const std::uint64_t eq = steps(o.equilibrate), end = steps(o.duration), every = steps(o.sample_interval);
  // Samples every `every` steps after the equilibration, the last at or before `end`.
  const std::uint64_t last = end >= eq ? eq + (end - eq) / every * every : eq;
  auto failed = [&](const std::string& why) {
    r.ok = false;
    r.failure = why;
    return r;
  };
  if (const Outcome out = sim.run_until(eq); !out.ok()) return failed(out.message);
  (void)sim.take_diagnostics();  // the wall forces are averaged from here
  int samples = 0;
  std::array<double, kSpeciesCount> kT{};
  GridSampler sampler(eq + every, every, last, /*diagnostics=*/false, [&](const Frame& f) {
    const auto k = species_kinetics(*f.state, m);
    for (int sp = 0; sp < kSpeciesCount; ++sp) kT[std::size_t(sp)] += k[std::size_t(sp)].kT;
    r.gr.add(big_pair_correlation(*f.state, m.Lx, m.Ly));
    ++samples;
  });
  sim.attach(sampler);
  if (const Outcome out = sim.run_until(last); !out.ok()) return failed(out.message);
  const Diagnostics dg = sim.take_diagnostics();
  if (samples == 0) return failed("no sample between equilibrate and duration");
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

SegregationRun measure_segregation_run(const Setting& s, const Model& scene, const DiscState& init, double duration,
                                       const GuardLimits& guard) {
  Model m = scene;
  m.dt = s.dt;
  SegregationRun r;
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(make_backend(backend_spec(s), m, init), study_options(guard));
  const Outcome out = sim.run_until(std::max<std::uint64_t>(1, sim.steps(duration)));
  if (!out.ok()) {  // the guard stopped it early
    r.ok = false;
    r.failure = out.message;
    return r;
  }
  const DiscState& st = sim.state();
  r.order = segregation_order(st, m.Lx, m.Ly).order;
  r.order_cg = coarse_segregation(st, m.Lx, m.Ly).order;
  r.m_star = stripe_pattern(big_structure_factor(st, m.Lx, m.Ly), m.Lx).m_star;
  r.stripes = stripe_profile(st, m.Lx).count;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

SegregationEnsemble segregation_ensemble(const std::vector<SegregationRun>& runs) {
  SegregationEnsemble e;
  std::vector<double> order, order_cg, mstar, stripes, wall;
  for (const auto& r : runs) {
    if (!r.ok) {
      ++e.failed;
      continue;
    }
    order.push_back(r.order);
    order_cg.push_back(r.order_cg);
    mstar.push_back(double(r.m_star));
    stripes.push_back(double(r.stripes));
    wall.push_back(r.wall_s);
  }
  e.wall_s = moments(wall).mean;
  e.runs = int(order.size());
  auto put = [](const std::vector<double>& v, double& mean, double& se, double& sd) {
    const Moments m = moments(v);
    mean = m.mean;
    se = m.sem;
    sd = m.sd;
  };
  put(order, e.order, e.order_se, e.order_sd);
  put(order_cg, e.order_cg, e.order_cg_se, e.order_cg_sd);
  put(mstar, e.m_star, e.m_star_se, e.m_star_sd);
  put(stripes, e.stripes, e.stripes_se, e.stripes_sd);
  return e;
}

}  // namespace trayseg::accuracy
