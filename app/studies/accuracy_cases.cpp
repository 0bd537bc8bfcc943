// `trayseg accuracy`: the settings and the isolated, deterministic cases
// (head-on collisions, the free disc on the driven tray, three-disc chains).
#include "app/studies/accuracy_internal.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/driver/simulation.hpp"
#include "app/studies/study_sampler.hpp"
#include "physics/analysis/observables.hpp"
#include "physics/model/constants.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace trayseg::accuracy {

using namespace detail;

Model detail::isolated_model(double dt) {
  Model m;
  m.dt = dt;
  m.drive = TrayDrive{0.0, 0.0};
  m.Gamma = 0.0;
  for (auto& s : m.species) s.drag = 1e-300;
  return m;
}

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

BackendSpec backend_spec(const Setting& s) {
  if (s.backend != "reference" && s.backend != "box2d")
    throw std::invalid_argument("accuracy: no in-process backend '" + s.backend +
                                "' (LAMMPS rows run as decks: lammps_peer.hpp)");
  BackendSpec b;  // one thread; the other options keep the backends' defaults
  b.name = s.backend;
  if (s.velocity_iterations > 0) b.box2d.velocity_iterations = s.velocity_iterations;
  if (s.substeps > 0) b.box2d.substeps = s.substeps;
  return b;
}

namespace {

// The Simulation of an isolated case: the setting's backend on `m` (whose dt
// becomes the setting's) from `init`, with the guard of `trayseg run`.
Simulation case_simulation(const Setting& s, Model m, const DiscState& init) {
  m.dt = s.dt;
  return Simulation(make_backend(backend_spec(s), m, init), study_options(guard_limits(0.0)));
}

// A case the guard stopped: its message for the caller, if it asked.
void stopped(const Outcome& r, std::string* failure) {
  if (failure) *failure = r.message;
}

}  // namespace

// ---- deterministic ----------------------------------------------------------

std::string CollisionCase::name() const {
  return std::string(species_name(a)) + "-" + (b < 0 ? "wall" : species_name(b)) + "@" + fmt(speed, "%g");
}

std::vector<CollisionCase> collision_cases() {
  std::vector<CollisionCase> c;
  const int pairs[5][2] = {{0, 0}, {0, 1}, {1, 1}, {0, -1}, {1, -1}};
  for (const auto& p : pairs)
    for (double v : {0.1, 1.0, 10.0, 100.0, 200.0}) c.push_back({p[0], p[1], v});
  return c;
}

Collision measure_collision(const Setting& s, const CollisionCase& c, std::string* failure, double phase) {
  const Model m = isolated_model(s.dt);
  // The surfaces 0.01 cm apart, moved by `phase` of a step's travel, less the
  // whole steps of free flight beyond the last two: the same contact start
  // within its step, without the 0.1 s approach of the slowest case.
  const double step = c.speed * s.dt;  // cm travelled per step before the contact
  const double whole = std::floor(0.01 / step);
  const double gap = 0.01 - std::max(0.0, whole - 2) * step + phase * step;  // cm
  const double Da = case_diameter(c.a), Db = c.b < 0 ? 0 : case_diameter(c.b);
  DiscState d;
  if (c.b < 0) {
    push_case_disc(d, c.a, 20.0, Da / 2 + gap, 0.0, -c.speed);
  } else {  // equal and opposite momenta
    const double Ma = m.species[c.a].mass, Mb = m.species[c.b].mass;
    push_case_disc(d, c.a, 20.0 - Da / 2 - gap / 2, 10.0, c.speed * Mb / (Ma + Mb), 0.0);
    push_case_disc(d, c.b, 20.0 + Db / 2 + gap / 2, 10.0, -c.speed * Ma / (Ma + Mb), 0.0);
  }
  Simulation sim = case_simulation(s, m, d);
  const DiscState& st = sim.state();  // at the last step run, which the guard checked
  auto overlap = [&]() { return c.b < 0 ? Da / 2 - st.y[0] : (Da + Db) / 2 - std::fabs(st.x[1] - st.x[0]); };
  const double tc_law = (c.b < 0 ? m.wall(c.a) : m.pair(c.a, c.b)).contact_time;
  const std::uint64_t max_steps = sim.steps(gap / c.speed + 20 * tc_law) + 100;
  double prev = overlap(), t_in = -1, t_out = -1;
  bool touched = false;
  Collision r;
  for (std::uint64_t k = 0; k < max_steps; ++k) {
    if (const Outcome o = sim.run_until(sim.step() + 1); !o.ok()) {
      stopped(o, failure);
      return r;
    }
    const double now = overlap(), t = sim.time();
    if (prev <= 0 && now > 0) {
      t_in = t - s.dt * now / (now - prev);  // the overlap is linear in t before the contact: exact
      touched = true;
    }
    if (prev > 0 && now <= 0 && touched) { t_out = t - s.dt * now / (now - prev); break; }
    // An impulse solver (Box2D) may reverse the velocities without the
    // reported state ever overlapping: an instantaneous contact, t_c = 0.
    const double separating = c.b < 0 ? st.vy[0] : st.vx[1] - st.vx[0];
    if (!touched && separating > 0) { t_in = t_out = t; break; }
    prev = now;
  }
  if (t_out < 0) return r;  // never separated within 20 contact times
  if (const Outcome o = sim.run_until(sim.step() + 5); !o.ok()) {
    stopped(o, failure);
    return r;
  }
  r.e = c.b < 0 ? st.vy[0] / c.speed : (st.vx[1] - st.vx[0]) / c.speed;
  r.tc = t_out - t_in;
  r.start_phase = t_in / s.dt - std::floor(t_in / s.dt);
  return r;
}

std::vector<double> contact_phases(int n) {
  std::vector<double> p;
  for (int k = 0; k < n; ++k) p.push_back(double(k) / n);
  return p;
}

PhaseScan scan_collision(const Setting& s, const CollisionCase& c, int phases, std::string* failure) {
  const Model m = isolated_model(s.dt);
  const double e_law = m.restitution, tc_law = (c.b < 0 ? m.wall(c.a) : m.pair(c.a, c.b)).contact_time;
  PhaseScan r;
  double e_sum = 0, tc_sum = 0, e_worst = 0, tc_worst = 0;
  int measured = 0;
  auto one = [&](double phase) {
    std::string why;
    const Collision k = measure_collision(s, c, &why, phase);
    ++r.phases;
    r.start_phase.push_back(k.start_phase);
    if (!std::isfinite(k.e) || !std::isfinite(k.tc)) {
      if (failure && failure->empty() && !why.empty()) *failure = "phase " + fmt(phase, "%g") + ": " + why;
      ++r.unmeasured;
      return;
    }
    const double de = std::fabs(k.e / e_law - 1), dtc = std::fabs(k.tc / tc_law - 1);
    if (measured == 0 || de > e_worst) r.worst_phase = phase;
    e_worst = std::max(e_worst, de);
    tc_worst = std::max(tc_worst, dtc);
    e_sum += de;
    tc_sum += dtc;
    r.e_min = measured == 0 ? k.e : std::min(r.e_min, k.e);
    r.e_max = measured == 0 ? k.e : std::max(r.e_max, k.e);
    ++measured;
  };
  for (const double phase : contact_phases(phases)) one(phase);
  // e jumps where the contact's start or end crosses a step (the dashpot
  // force switches on and off at once), and the band between the two can be
  // narrower than 1 / phases: also start it kEdge of a step either side of
  // a step boundary (the start phase of phase 0 is measured, so phase
  // 1 - s0 +- kEdge starts the contact there).
  constexpr double kEdge = 1e-4;  // of a step (1)
  const double s0 = r.start_phase.empty() ? kNaN : r.start_phase.front();
  if (phases > 0 && std::isfinite(s0))
    for (const double to : {kEdge, 1 - kEdge}) {
      const double p = to - s0;
      one(p - std::floor(p));
    }
  if (measured > 0) {
    r.e_mean = e_sum / measured;
    r.tc_mean = tc_sum / measured;
  }
  if (measured > 0 && r.unmeasured == 0) {  // a worst case over some of the phases is not the worst case
    r.e_worst = e_worst;
    r.tc_worst = tc_worst;
  }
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

FreeDisc measure_free_disc(const Setting& s, int species, int periods, std::string* failure) {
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
  Simulation sim = case_simulation(s, m, d);
  const double period = 1.0 / m.drive.frequency;
  const std::uint64_t total = sim.steps(periods * period);
  const std::uint64_t every = std::max<std::uint64_t>(1, total / (400 * std::uint64_t(periods)));
  const std::uint64_t last = (total + every - 1) / every * every;  // the first multiple of every at or past total
  std::vector<double> t, vx, x;
  double unwrap = 0, prev = 0;
  GridSampler samples(every, every, last, /*diagnostics=*/false, [&](const Frame& f) {
    const DiscState& st = *f.state;
    if (!t.empty() && st.x[0] - prev > m.Lx / 2) unwrap -= m.Lx;
    if (!t.empty() && st.x[0] - prev < -m.Lx / 2) unwrap += m.Lx;
    prev = st.x[0];
    t.push_back(f.time);
    vx.push_back(st.vx[0]);
    x.push_back(st.x[0] + unwrap);
  });
  sim.attach(samples);
  if (const Outcome o = sim.run_until(last); !o.ok()) {
    stopped(o, failure);
    return FreeDisc{};
  }
  const Sinusoid fv = fit_sinusoid(t, vx, w), fx = fit_sinusoid(t, x, w);
  return {fv.amplitude, fv.lag, fx.amplitude, fx.lag};
}

std::string ChainCase::name() const { return std::string("chain-") + species_name(species); }
std::vector<ChainCase> chain_cases() { return {{0}, {1}}; }

std::array<double, 3> measure_chain(const Setting& s, const ChainCase& c, std::string* failure) {
  const Model m = isolated_model(s.dt);
  const double D = case_diameter(c.species), v = 10.0, gap = 0.01;  // cm, cm/s, cm
  DiscState d;
  push_case_disc(d, c.species, 20.0 - D - gap, 10.0, v, 0.0);  // striker
  push_case_disc(d, c.species, 20.0, 10.0, 0.0, 0.0);          // two touching discs
  push_case_disc(d, c.species, 20.0 + D, 10.0, 0.0, 0.0);
  Simulation sim = case_simulation(s, m, d);
  // Approach, then 20 pair contact times: the chain has separated long before.
  const double t_end = gap / v + 20 * m.pair(c.species, c.species).contact_time;
  if (const Outcome o = sim.run_for(t_end); !o.ok()) {
    stopped(o, failure);
    return {kNaN, kNaN, kNaN};
  }
  const DiscState& st = sim.state();
  return {st.vx[0] / v, st.vx[1] / v, st.vx[2] / v};
}

Deterministic measure_deterministic(const Setting& s, int phases) {
  Deterministic r;
  std::string why;
  auto note = [&](const std::string& name) {
    if (!why.empty()) r.failures.push_back(name + ": " + why);
    why.clear();
  };
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    r.free[std::size_t(sp)] = measure_free_disc(s, sp, 4, &why);
    note(std::string("free-") + species_name(sp));
  }
  for (const auto& c : collision_cases()) {
    r.collisions.push_back(measure_collision(s, c, &why));
    note(c.name());
    if (phases <= 0) continue;
    r.scans.push_back(scan_collision(s, c, phases, &why));
    note(c.name() + " phase scan");
  }
  for (const auto& c : chain_cases()) {
    r.chains.push_back(measure_chain(s, c, &why));
    note(c.name());
  }
  return r;
}

}  // namespace trayseg::accuracy
