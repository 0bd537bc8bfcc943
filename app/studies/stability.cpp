#include "app/studies/stability.hpp"

#include "physics/model/contact_law.hpp"
#include "app/util/format.hpp"
#include "app/driver/guard.hpp"
#include "app/setup/initial_state.hpp"
#include "app/util/parallel.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/output_folder.hpp"
#include "app/io/scenario.hpp"
#include "app/studies/study_sampler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace trayseg::stability {

namespace fs = std::filesystem;

namespace {


std::string fmt(double v, const char* f = "%.3g") { return format_number(v, f); }

// The paper's model at the stripes point; `extra` is TOML appended to it
// and `sets` are --set overrides, as a user would write them.
Scenario scenario(const std::string& name, const std::string& extra, const std::vector<std::string>& sets) {
  return parse_scenario("[species.big]\narea_fraction = 0.30\n[species.small]\narea_fraction = 0.34\n" + extra,
                        "stability case '" + name + "'", sets, nullptr, false);
}

void push_disc(DiscState& d, const Scenario& s, int species, double x, double y, double vx, double vy) {
  d.x.push_back(x); d.y.push_back(y); d.vx.push_back(vx); d.vy.push_back(vy);
  d.diameter.push_back(species == 0 ? s.big.diameter : s.small.diameter);
  d.species.push_back(std::uint8_t(species));
  d.fixed.push_back(0);
}

// No drive, no noise, drag 1e-12 g/s: the contact law alone.
const std::vector<std::string> kIsolated = {"tray.amplitude=0", "noise.Gamma=0", "species.big.drag=1e-12",
                                            "species.small.drag=1e-12"};

double mean_kinetic(const DiscState& d, const Model& m) {
  double e = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    e += 0.5 * m.species[d.species[i]].mass * (d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i]);
  return d.size() ? e / double(d.size()) : 0.0;
}

// Calls f(overlap (cm), the diameter it is measured against (cm)) for every
// wall contact and every pair of a state (all pairs: the cases are small or
// checked once), overlapping or not.
template <class F> void for_each_contact(const DiscState& d, double Lx, double Ly, F f) {
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double ri = d.diameter[i] / 2;
    f(ri - d.y[i], d.diameter[i]);
    f(d.y[i] + ri - Ly, d.diameter[i]);
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      double dx = d.x[j] - d.x[i];
      dx -= Lx * std::round(dx / Lx);
      f(ri + d.diameter[j] / 2 - std::hypot(dx, d.y[j] - d.y[i]), std::min(d.diameter[i], d.diameter[j]));
    }
  }
}

// Largest overlap / min(D_i, D_j) of a state, walls counting with D_i (1).
double max_overlap_of(const DiscState& d, double Lx, double Ly) {
  double worst = 0;
  for_each_contact(d, Lx, Ly, [&](double ov, double D) { worst = std::max(worst, ov / D); });
  return worst;
}

// Elastic energy of the overlaps, k_n delta^2 / 2 per contact (erg).
double elastic_energy(const DiscState& d, double Lx, double Ly, double kn) {
  double e = 0;
  for_each_contact(d, Lx, Ly, [&](double ov, double) { e += ov > 0 ? 0.5 * kn * ov * ov : 0.0; });
  return e;
}

// One backend of a case: which backend, and what the case expects of it.
struct Variant {
  std::string backend;                 // "reference" | "box2d"
  std::vector<std::string> sets;       // extra --set for this backend
  std::string expect;                  // "ok" | "refused" | "any"
};

struct Case {
  std::string name;
  std::string what;                    // one line for the report
  std::string toml;                    // appended to the base scenario
  std::vector<std::string> sets;       // --set of every variant
  double duration = 1;                 // simulated time (s)
  double check_interval = 1e-3;        // simulated time between checks (s); at least one step
  // The initial state; empty: build_initial_state(s).
  std::function<DiscState(const Scenario&)> state;
  // A second stage: after `duration`, the state continues under a scenario
  // with these --set (the mid-run change), for `duration2` more.
  std::vector<std::string> then_sets;
  double duration2 = 0;
  std::vector<Variant> variants;
  // The overlap bound of the case (1); 0 = kOverlapBound. Impact cases use
  // 1.1 x the law's undamped maximum v sqrt(m_eff / k_n) / D of their
  // fastest contact: at 200 cm/s the paper's springs overlap by ~0.4 D.
  double overlap_bound = 0;
};

// The contact law's undamped largest overlap for an impact at v (cm/s) of
// effective mass m_eff (g), over the diameter D (cm) it is measured against.
double law_overlap(double v, double m_eff, double kn, double D) { return v * std::sqrt(m_eff / kn) / D; }

std::vector<Case> cases() {
  std::vector<Case> c;
  const double big_d = 1.0, small_d = 0.7;  // cm (the paper's)
  const Scenario base = scenario("base", "", {});
  const Model bm = base.model();
  const double Mb = bm.species[0].mass, Ms = bm.species[1].mass, kn = base.kn;
  c.push_back({"stripes-0.34-0.30", "the paper's stripes point, full drive and noise (baseline)", "", {}, 2.0, 1e-3, {},
               {}, 0, {{"reference", {}, "ok"}, {"box2d", {}, "ok"}}});
  c.push_back({"dense-0.34-0.50", "total area fraction 0.84, mass ratio 33, full drive", "",
               {"species.big.area_fraction=0.50"}, 2.0, 1e-3, {}, {}, 0,
               {{"reference", {}, "ok"}, {"box2d", {}, "any"}}});
  c.push_back({"glass-0.18-0.70", "total 0.88 (no overlap-free mixed state exists): compressed start, 0.05 D",
               "", {"species.big.area_fraction=0.70", "species.small.area_fraction=0.18", "init.max_overlap=0.05"},
               2.0, 1e-3, {}, {}, 0, {{"reference", {}, "ok"}, {"box2d", {}, "any"}}});
  // Head-on at 200 cm/s: big-big, big-small, small-small (zero momentum),
  // big and small onto the bottom wall; contacts begin at t = 1 ms.
  c.push_back({"impact-200", "head-on impacts at 200 cm/s: three pair types and both species onto a wall", "",
               kIsolated, 0.02, 3e-5,
               [=](const Scenario& s) {
                 const Model m = s.model();
                 DiscState d;
                 const double v = 200, gap = v * 1e-3;
                 int row = 0;
                 for (auto [a, b] : {std::pair{0, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
                   const double Da = a ? small_d : big_d, Db = b ? small_d : big_d, y = 6.0 + 4.0 * row++;
                   const double Ma = m.species[a].mass, Mb = m.species[b].mass;
                   push_disc(d, s, a, 20 - Da / 2 - gap / 2, y, v * Mb / (Ma + Mb), 0);
                   push_disc(d, s, b, 20 + Db / 2 + gap / 2, y, -v * Ma / (Ma + Mb), 0);
                 }
                 push_disc(d, s, 0, 10, big_d / 2 + gap, 0, -v);
                 push_disc(d, s, 1, 30, small_d / 2 + gap, 0, -v);
                 return d;
               },
               {}, 0,
               // Box2D at 4e-3 s finds the contacts a Step late, 0.8 cm deep.
               {{"reference", {}, "ok"}, {"box2d", {"box2d.dt=1e-3"}, "ok"}, {"box2d", {"box2d.dt=4e-3"}, "any"}},
               1.1 * std::max({law_overlap(200, Mb / 2, kn, big_d), law_overlap(200, Mb * Ms / (Mb + Ms), kn, small_d),
                               law_overlap(200, Ms / 2, kn, small_d), law_overlap(200, Mb, kn, big_d),
                               law_overlap(200, Ms, kn, small_d)})});
  // A light disc resting on the wall, two heavy ones hitting it from above
  // left and above right at 200 cm/s toward its centre.
  c.push_back({"squeeze-wall", "a light disc on the wall hit by two heavy ones at 100 cm/s (mass ratio 33)", "",
               kIsolated, 0.03, 3e-5,
               [=](const Scenario& s) {
                 DiscState d;
                 const double r = small_d / 2, R = big_d / 2, v = 100, dist = r + R + 0.1;
                 push_disc(d, s, 1, 20, r, 0, 0);
                 for (double side : {-1.0, 1.0}) {
                   const double ang = kPi / 4;
                   push_disc(d, s, 0, 20 + side * dist * std::cos(ang), r + dist * std::sin(ang),
                             -side * v * std::cos(ang), -v * std::sin(ang));
                 }
                 return d;
               },
               {}, 0, {{"reference", {}, "ok"}, {"box2d", {"box2d.dt=1e-3"}, "any"}},
               // Upper estimate: both heavy discs' momenta into the two springs
               // in series of the light one (k_n / 2), all of it on one.
               1.1 * law_overlap(100, 2 * Mb, kn / 2, small_d)});
  // Across the seam at speed, and into the corners of seam and wall.
  c.push_back({"seam-corners", "a big pair colliding across the seam at 200 cm/s; a small and a big disc driven at "
                               "(150, 150) cm/s into the corners of seam and wall",
               "", kIsolated, 0.05, 3e-5,
               [=](const Scenario& s) {
                 DiscState d;
                 push_disc(d, s, 0, s.Lx - 0.6, 10, 100, 0);
                 push_disc(d, s, 0, 0.6, 10, -100, 0);
                 push_disc(d, s, 1, 0.2, 0.4, -150, -150);
                 push_disc(d, s, 0, 0.3, s.Ly - 0.55, -150, 150);
                 return d;
               },
               {}, 0, {{"reference", {}, "ok"}, {"box2d", {"box2d.dt=1e-3"}, "ok"}},
               1.1 * std::max({law_overlap(200, Mb / 2, kn, big_d), law_overlap(150, Mb, kn, big_d),
                               law_overlap(150, Ms, kn, small_d)})});
  // Time steps near and above the limits.
  const double limit = contact_limits(bm).stability_limit;
  c.push_back({"dt-0.9-limit", "the reference at 0.9 x its single-contact stability limit (" + fmt(0.9 * limit) +
                                   " s) on the stripes point",
               "", {"run.dt=" + fmt(0.9 * limit, "%.6g")}, 2.0, 1e-3, {}, {}, 0, {{"reference", {}, "any"}}});
  for (double f : {0.5, 0.25})
    c.push_back({"dt-" + fmt(f, "%g") + "-limit",
                 "the reference at " + fmt(f, "%g") + " x its stability limit (" + fmt(f * limit) + " s) on the stripes point",
                 "", {"run.dt=" + fmt(f * limit, "%.6g")}, 2.0, 1e-3, {}, {}, 0, {{"reference", {}, "any"}}});
  c.push_back({"dt-above-limit", "the reference at 1.1 x its stability limit: refused before it runs", "",
               {"run.dt=" + fmt(1.1 * limit, "%.6g")}, 0.1, 1e-3, {}, {}, 0, {{"reference", {}, "refused"}}});
  // 4e-3 s is the coarsest step that resolves the 12 Hz drive (20 steps per
  // period); 1e-2 s does not and is refused.
  c.push_back({"box2d-coarse-dt", "Box2D at dt = 4e-3 s and 1e-2 s on the stripes point", "", {}, 2.0, 1e-3, {}, {}, 0,
               {{"box2d", {"box2d.dt=4e-3"}, "any"}, {"box2d", {"box2d.dt=1e-2"}, "refused"}}});
  // Overlapping input: above the run's 0.5 D guard (refused), below it (run).
  for (const double ov : {0.6, 0.3}) {
    const bool refused = ov > 0.5;
    c.push_back({"overlap-input-" + fmt(ov, "%g"),
                 "an initial state with two big discs overlapping by " + fmt(ov, "%g") + " D" +
                     (refused ? ": refused" : " (below the 0.5 D guard): pushed apart"),
                 "", kIsolated, refused ? 0.01 : 0.02, 3e-5,
                 [=](const Scenario& s) {
                   DiscState d;
                   push_disc(d, s, 0, 20, 10, 0, 0);
                   push_disc(d, s, 0, 20 + (1 - ov) * big_d, 10, 0, 0);
                   return d;
                 },
                 {}, 0,
                 {{"reference", {}, refused ? "refused" : "any"}, {"box2d", {"box2d.dt=1e-3"}, refused ? "refused" : "any"}}});
  }
  // The tau_b = tau_s continuation: 1 s of the stripes point, then the small
  // discs' mass raised to tau_b mu_s = 1.2143 g for 1 s more.
  c.push_back({"mid-run-tau-equal", "1 s of the stripes point, then M_s = tau_b mu_s (1.2143 g) for 1 s", "", {}, 1.0,
               1e-3, {}, {"species.small.mass=1.2142857142857142"}, 1.0,
               {{"reference", {}, "ok"}, {"box2d", {}, "ok"}}});
  return c;
}

// One stage of a case through a Simulation: the guard of `trayseg run`
// (`limits`), checked at every check_interval and at the end, where the row
// also takes its largest overlap and kinetic energy. `st` is the stage's
// initial state and becomes its final one; `t_offset` (s) the time at which
// the stage starts, and then at which it ended. Returns the driver's
// message if the run did not complete.
std::optional<std::string> run_stage(const Case& c, std::unique_ptr<Backend> b, double duration,
                                     const GuardLimits& limits, const Model& m, double e0, double& t_offset,
                                     DiscState& st, Row& row) {
  const double dt = b->model().dt;
  const std::uint64_t every = std::max<std::uint64_t>(1, steps_of(c.check_interval, dt));
  Simulation sim(std::move(b), study_options(limits, every));
  const std::uint64_t total = std::max<std::uint64_t>(1, sim.steps(duration));
  GridSampler checks(every, every, total, /*diagnostics=*/true, [&](const Frame& f) {
    row.max_overlap = std::max(row.max_overlap, f.diagnostics->max_overlap);
    row.energy = std::max(row.energy, mean_kinetic(*f.state, m) / e0);
  }, /*at_end=*/true);
  sim.attach(checks);
  const Outcome r = sim.run_until(total);
  row.steps += r.step;
  row.t_end = t_offset + r.time;
  st = sim.state();  // the final state, or the one the guard refused
  if (!r.ok()) {
    // The refused state counts too: the guard checked it, no sample took it.
    row.max_overlap = std::max(row.max_overlap, sim.backend().max_overlap());
    row.energy = std::max(row.energy, mean_kinetic(st, m) / e0);
    return r.message;
  }
  t_offset = row.t_end;
  return std::nullopt;
}

Row run_variant(const Case& c, const Variant& v, bool quick) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  Row row;
  row.case_name = c.name;
  row.backend = v.backend;
  row.expect = v.expect;
  std::vector<std::string> sets = c.sets;
  sets.push_back("run.backend=" + v.backend);
  const double scale = quick ? 0.2 : 1.0;
  sets.push_back("run.duration=" + fmt(c.duration * scale, "%.9g"));
  sets.insert(sets.end(), v.sets.begin(), v.sets.end());
  auto finish = [&](const std::string& status, const std::string& msg) {
    row.status = status;
    row.message = msg;
    row.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    return row;
  };
  // What a refused scenario asked for (the label below needs it loaded).
  for (const auto& kv : sets) {
    if (kv.rfind("run.dt=", 0) == 0 && v.backend == "reference") row.setting = "dt=" + kv.substr(7);
    if (kv.rfind("box2d.dt=", 0) == 0 && v.backend == "box2d") row.setting = "box2d dt=" + kv.substr(9);
  }
  Scenario s;
  DiscState init;
  try {
    s = scenario(c.name, c.toml, sets);
    row.setting = v.backend == "box2d" ? "box2d dt=" + fmt(s.backend_dt(), "%g") + " it=" +
                                             std::to_string(s.box2d.velocity_iterations) + " sub=" +
                                             std::to_string(s.box2d.substeps)
                                       : "dt=" + fmt(s.dt, "%g");
    init = c.state ? c.state(s) : build_initial_state(s);
  } catch (const ScenarioError& e) {
    return finish("refused", e.what());
  }
  GuardLimits limits = guard_limits(s.init_max_overlap);
  Model m = s.model();
  const double ov0 = max_overlap_of(init, s.Lx, s.Ly);
  // An overlap present at the start is not the backend's doing.
  row.overlap_bound = std::max({c.overlap_bound > 0 ? c.overlap_bound : kOverlapBound, 2 * s.init_max_overlap, ov0});
  {  // The run's own check of an initial state.
    const double ov = ov0;
    if (auto trip = check_state(init, m, v.backend, limits))
      return finish("refused", "the initial state: " + describe(*trip, init, 0, 0.0, v.backend));
    if (auto trip = check_overlap(init, m, v.backend, ov, limits))
      return finish("refused", "the initial state: " + describe(*trip, init, 0, 0.0, v.backend));
  }
  // Energy scale per disc: the initial kinetic plus elastic energy, or what a
  // free disc has on the driven tray (eq. 5) plus the bath's kT = Gamma / mu,
  // whichever is larger; a second stage with another model may raise it.
  auto bath_scale = [](const DiscState& d, const Model& mm) {
    double bath = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const auto& sp = mm.species[d.species[i]];
      const double u = free_response(mm.drive, sp.mass / sp.drag).velocity_amplitude;
      bath += 0.5 * sp.mass * u * u * 0.5 + mm.Gamma / sp.drag;  // <v^2> = U^2 / 2 over a period
    }
    return d.size() ? bath / double(d.size()) : 0.0;
  };
  double e0 = mean_kinetic(init, m) + (init.size() ? elastic_energy(init, s.Lx, s.Ly, s.kn) / double(init.size()) : 0.0);
  e0 = std::max({e0, bath_scale(init, m), 1e-12});
  DiscState st = init;
  double t_offset = 0;
  const int stages = c.then_sets.empty() ? 1 : 2;
  for (int stage = 0; stage < stages; ++stage) {
    if (stage == 1) {
      std::vector<std::string> s2 = sets;
      s2.insert(s2.end(), c.then_sets.begin(), c.then_sets.end());
      s2.push_back("run.duration=" + fmt(c.duration2 * scale, "%.9g"));
      try {
        s = scenario(c.name, c.toml, s2);
      } catch (const ScenarioError& e) {
        return finish("refused", std::string("the second stage: ") + e.what());
      }
      m = s.model();
      // The velocities carry over, so new masses change the kinetic energy at once.
      e0 = std::max({e0, bath_scale(st, m), mean_kinetic(st, m)});
    }
    std::unique_ptr<Backend> b;
    try {
      b = make_backend(s, st, 1);
    } catch (const std::exception& e) {
      return finish("refused", e.what());
    }
    if (const std::optional<std::string> stop = run_stage(c, std::move(b), s.duration, limits, m, e0, t_offset, st, row))
      return finish("stopped", (stage == 1 ? "the second stage: " : "") + *stop);
  }
  const bool within = row.max_overlap <= row.overlap_bound && row.energy <= kEnergyBound;
  return finish(within ? "ok" : "bounds",
                within ? "" : std::string("beyond ") + (row.max_overlap > row.overlap_bound ? "the overlap" : "the energy") + " bound");
}

}  // namespace

bool met(const Row& r) { return r.expect == "any" || r.status == r.expect; }

bool selected(const std::string& only, const std::string& name) {
  if (only.empty()) return true;
  std::stringstream ss(only);
  for (std::string part; std::getline(ss, part, ',');)
    if (!part.empty() && name.find(part) != std::string::npos) return true;
  return false;
}

std::vector<Row> run_cases(const Options& o) {
  std::vector<std::pair<const Case*, const Variant*>> work;
  static const std::vector<Case> all = cases();
  for (const auto& c : all)
    if (selected(o.only, c.name))
      for (const auto& v : c.variants) work.push_back({&c, &v});
  std::vector<Row> rows(work.size());
  parallel_for(work.size(), o.jobs, [&](std::size_t i) { rows[i] = run_variant(*work[i].first, *work[i].second, o.quick); },
               [&](std::size_t i, std::size_t) {
                 if (o.progress)
                   std::fprintf(stderr, "  %s %s (%s): %s%s\n", rows[i].case_name.c_str(), rows[i].backend.c_str(),
                                rows[i].setting.c_str(), rows[i].status.c_str(),
                                met(rows[i]) ? "" : "  (NOT AS EXPECTED)");
               });
  return rows;
}

int stability_command(const Options& o) {
  const fs::path out = o.out.empty() ? fs::path("runs/stability") : fs::path(o.out);
  if (o.jobs < 1) {
    std::cerr << "error: --jobs " << o.jobs << ": at least 1\n";
    return kExitBadInput;
  }
  {  // every part of --only must select a case: a typo would give an empty report
    std::stringstream ss(o.only);
    const std::vector<Case> all = cases();
    for (std::string part; std::getline(ss, part, ',');) {
      bool any = false;
      for (const auto& c : all) any = any || (!part.empty() && selected(part, c.name));
      if (!any) {
        std::cerr << "error: --only '" << o.only << "': '" << part << "' is in no case's name; the cases are:";
        for (const auto& c : all) std::cerr << " " << c.name;
        std::cerr << "\n";
        return kExitBadInput;
      }
    }
  }
  try {
    check_output_folder(out, o.force, /*out_given=*/!o.out.empty());
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Row> rows = run_cases(o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int unmet = 0;
  for (const auto& r : rows) unmet += met(r) ? 0 : 1;
  try {
    fs::create_directories(out);
    auto csv_text = [](std::string s) {
      for (char& ch : s)
        if (ch == '"') ch = '\'';
      return "\"" + s + "\"";
    };
    std::ofstream csv(out / "stability.csv");
    csv << "case,backend,setting,status,expect,met,steps,t_end_s,max_overlap_over_D,overlap_bound,energy_over_E0,"
           "energy_bound,wall_s,message\n";
    for (const auto& r : rows)
      csv << r.case_name << "," << r.backend << "," << csv_text(r.setting) << "," << r.status << "," << r.expect << ","
          << (met(r) ? 1 : 0) << "," << r.steps << "," << fmt(r.t_end, "%.6g") << "," << fmt(r.max_overlap, "%.4g")
          << "," << fmt(r.overlap_bound, "%g") << "," << fmt(r.energy, "%.4g") << "," << fmt(kEnergyBound, "%g") << ","
          << fmt(r.wall_seconds, "%.1f") << "," << csv_text(r.message) << "\n";
    std::ostringstream md;
    md << "# Stability report\n\n`trayseg stability" << (o.quick ? " --quick" : "") << "`: " << rows.size()
       << " rows, " << unmet << " not as expected, " << fmt(wall, "%.0f")
       << " s of wall time. Bounds: overlap / min(D_i, D_j) <= " << fmt(kOverlapBound, "%g")
       << " (or twice a compressed start's init.max_overlap), largest kinetic energy per disc <= "
       << fmt(kEnergyBound, "%g") << " E0 (app/studies/stability.hpp). Status: ok (within the bounds), bounds (ran, "
          "beyond a bound), stopped (the run's guard stopped it), refused (before running).\n\n"
       << "| case | backend | setting | expect | status | t (s) | max overlap / D | E_max / E0 | wall s | message |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
      std::string msg = r.message;
      for (char& ch : msg)
        if (ch == '|' || ch == '\n') ch = ' ';
      md << "| " << r.case_name << " | " << r.backend << " | " << r.setting << " | " << r.expect << " | "
         << (met(r) ? r.status : "**" + r.status + "** (not as expected)") << " | " << fmt(r.t_end, "%.4g") << " | "
         << fmt(r.max_overlap, "%.3g") << " | " << fmt(r.energy, "%.3g") << " | " << fmt(r.wall_seconds, "%.1f")
         << " | " << msg << " |\n";
    }
    md << "\nCases:\n\n";
    for (const auto& c : cases())
      if (selected(o.only, c.name)) md << "- `" << c.name << "`: " << c.what << "\n";
    std::ofstream(out / "stability.md") << md.str();
    std::cout << md.str();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
  std::cerr << "wrote " << out.string() << "/stability.{csv,md}: " << rows.size() << " rows, " << unmet
            << " not as expected\n";
  return unmet == 0 ? kExitOk : kExitFailure;
}

}  // namespace trayseg::stability
