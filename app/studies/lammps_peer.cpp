#include "app/studies/lammps_peer.hpp"

#include "physics/analysis/analysis.hpp"
#include "app/io/dump.hpp"
#include "app/studies/export_lammps.hpp"
#include "app/driver/guard.hpp"
#include "app/driver/simulation.hpp"
#include "physics/analysis/observables.hpp"
#include "app/util/shell.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace trayseg::accuracy {

namespace fs = std::filesystem;

namespace {

constexpr double kContactStart = 2e-3;  // s: every collision case touches at this time

// The schema's defaults (the paper's model), discs given in memory.
Scenario base_scenario(double dt) {
  Scenario s = parse_scenario("[init]\nkind = \"file\"\nfile = \"(in memory)\"\n", "accuracy: LAMMPS peer", {},
                              nullptr, /*check_files=*/false);
  s.dt = dt;
  return s;
}

// As accuracy_cases.cpp's isolated_model: no drive, no noise, (almost) no drag.
Scenario isolated_scenario(double dt) {
  Scenario s = base_scenario(dt);
  s.amplitude = 0.0;
  s.Gamma = 0.0;
  s.big.drag = s.small.drag = 1e-12;  // g/s: tau = 1e12 s
  return s;
}

// steps_of (app/driver/simulation.hpp), at least one step.
std::uint64_t at_least_one_step(double t, double dt) { return std::max<std::uint64_t>(1, steps_of(t, dt)); }


std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<std::map<std::string, double>> read_series(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error(p.string() + ": no series");
  auto fields = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    if (!l.empty() && l.back() == ',') out.push_back("");
    return out;
  };
  std::string line;
  std::vector<std::string> names;
  if (std::getline(f, line)) names = fields(line);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    const auto c = fields(line);
    std::map<std::string, double> row;
    for (std::size_t k = 0; k < c.size() && k < names.size(); ++k)
      if (!c[k].empty()) row[names[k]] = std::strtod(c[k].c_str(), nullptr);
    rows.push_back(row);
  }
  return rows;
}

std::string find_lammps() {
  if (const char* e = std::getenv("TRAYSEG_LMP"); e && *e) return e;
  const char* path = std::getenv("PATH");
  std::stringstream ps(path ? path : "");
  for (std::string dir; std::getline(ps, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path c = fs::path(dir) / "lmp";
    std::error_code ec;
    if (fs::is_regular_file(c, ec) && (fs::status(c, ec).permissions() & fs::perms::owner_exec) != fs::perms::none)
      return c.string();
  }
  return "";
}

LammpsRun run_lammps(const LammpsPeer& p, const Scenario& s, const DiscState& init, const fs::path& dir) {
  const LammpsDeck deck = make_lammps_deck(s, init);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / kLammpsScript) << deck.script;
  std::ofstream(dir / kLammpsData) << deck.data;
  // Open MPI refuses root without these (lmp is an MPI program even on one rank).
  const std::string cmd = "cd " + shell_quote(dir.string()) +
                          " && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + shell_quote(p.lmp) +
                          " -in " + kLammpsScript + " -log log.lammps > screen.txt 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = read_text(dir / "log.lammps");
  if (rc != 0) {
    const std::string screen = read_text(dir / "screen.txt");
    const auto at = screen.find("ERROR");
    const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0);
    throw std::runtime_error(dir.string() + ": lmp failed (exit " + std::to_string(code) + ")" +
                             (at != std::string::npos ? ": " + screen.substr(at, screen.find('\n', at) - at) : ""));
  }
  LammpsRun r;
  std::stringstream ls(log);
  for (std::string line; std::getline(ls, line);) {
    double t = 0;
    int procs = 0;
    unsigned long long steps = 0, atoms = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %llu steps with %llu atoms", &t, &procs,
                    &steps, &atoms) == 4) {
      r.loop_seconds += t;
      r.steps += steps;
      r.atoms = std::size_t(atoms);
    }
  }
  if (r.steps == 0) throw std::runtime_error(dir.string() + "/log.lammps: no \"Loop time\" line");
  return r;
}

Cost measure_lammps_cost(const LammpsPeer& p, double dt, const Scenario& scene, const DiscState& warm,
                         double seconds, const fs::path& dir) {
  Scenario s = scene;
  s.dt = dt;
  auto deck_for = [&](std::uint64_t steps) {
    s.duration = double(steps) * dt;
    s.dump_interval = s.series_interval = s.duration;  // no output inside the timed loop
  };
  // Calibrate on a short run, then time one of about `seconds`.
  const std::uint64_t probe = std::max<std::uint64_t>(200, std::uint64_t(2e6 / double(std::max<std::size_t>(1, warm.size()))));
  deck_for(probe);
  const LammpsRun c = run_lammps(p, s, warm, dir / "calibrate");
  const double per_step = c.loop_seconds / double(c.steps);
  const std::uint64_t steps = std::max<std::uint64_t>(probe, std::uint64_t(seconds / std::max(per_step, 1e-9)));
  deck_for(steps);
  const LammpsRun r = run_lammps(p, s, warm, dir / "timed");
  Cost cost;
  cost.particle_steps_per_s = double(r.steps) * double(r.atoms) / r.loop_seconds;
  cost.wall_per_sim_s = r.loop_seconds / (double(r.steps) * dt);
  const auto frames = read_dump((dir / "timed" / kLammpsDump).string());
  cost.stable = !frames.empty() && frames.back().discs.size() == warm.size() &&
                !check_state(frames.back().discs, s.model(), "lammps", guard_limits(0.0)).has_value();
  return cost;
}

Deterministic measure_lammps_deterministic(const LammpsPeer& p, double dt, const fs::path& dir) {
  Deterministic r;
  // ---- free discs: both species in one deck, far apart, on their steady
  // trajectories (eq. 5), sampled as accuracy_cases.cpp's measure_free_disc.
  {
    Scenario s = base_scenario(dt);
    s.Gamma = 0.0;
    const Model m = s.model();
    const int periods = 4;
    const double period = 1.0 / s.frequency, w = 2 * kPi * s.frequency;
    const std::uint64_t total = steps_of(periods * period, dt);
    const std::uint64_t every = std::max<std::uint64_t>(1, total / (400 * std::uint64_t(periods)));
    DiscState d;
    double x_centre[kSpeciesCount];
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      const FreeResponse u = free_response(m.drive, m.species[sp].mass / m.species[sp].drag);
      x_centre[sp] = 10.0 + 20.0 * sp;
      push_case_disc(d, sp, x_centre[sp] - u.velocity_amplitude / w * std::cos(-u.lag), 10.0, u.velocity(0.0), 0.0);
    }
    s.duration = double(total) * dt;
    s.dump_interval = double(every) * dt;
    s.series_interval = s.duration;
    run_lammps(p, s, d, dir / "free");
    const auto frames = read_dump((dir / "free" / kLammpsDump).string());
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      std::vector<double> t, vx, x;
      double unwrap = 0, prev = 0;
      for (std::size_t f = 1; f < frames.size(); ++f) {  // frame 0 is the start, which the reference does not sample
        const DiscState& st = frames[f].discs;
        if (!t.empty() && st.x[std::size_t(sp)] - prev > s.Lx / 2) unwrap -= s.Lx;
        if (!t.empty() && st.x[std::size_t(sp)] - prev < -s.Lx / 2) unwrap += s.Lx;
        prev = st.x[std::size_t(sp)];
        t.push_back(frames[f].time);
        vx.push_back(st.vx[std::size_t(sp)]);
        x.push_back(st.x[std::size_t(sp)] + unwrap);
      }
      if (t.size() < 8) continue;  // stays NaN: not measured
      const Sinusoid fv = fit_sinusoid(t, vx, w), fx = fit_sinusoid(t, x, w);
      r.free[std::size_t(sp)] = {fv.amplitude, fv.lag, fx.amplitude, fx.lag};
    }
    fs::remove(dir / "free" / kLammpsDump);
  }
  // ---- head-on collisions: every case of collision_cases() in one deck,
  // each touching at kContactStart; one frame per step.
  {
    Scenario s = isolated_scenario(dt);
    const Model m = s.model();
    const auto cases = collision_cases();
    DiscState d;
    struct Placed { std::size_t i, j; };
    std::vector<Placed> placed;
    int pair_slot = 0, wall_slot = 0;
    double tc_max = 0;
    for (const auto& c : cases) {
      const double gap = c.speed * kContactStart;  // cm
      const double Da = case_diameter(c.a);
      if (c.b < 0) {  // along the bottom wall, 4 cm apart
        const double x = 2.0 + 4.0 * wall_slot++;
        placed.push_back({d.size(), d.size()});
        push_case_disc(d, c.a, x, Da / 2 + gap, 0.0, -c.speed);
        tc_max = std::max(tc_max, m.wall(c.a).contact_time);
      } else {  // rows at y = 6, 10, 14 (one per pair type), 8 cm apart
        const int row = pair_slot / 5, col = pair_slot % 5;
        ++pair_slot;
        const double xc = 4.0 + 8.0 * col, y = 6.0 + 4.0 * row, Db = case_diameter(c.b);
        const double Ma = m.species[c.a].mass, Mb = m.species[c.b].mass;
        placed.push_back({d.size(), d.size() + 1});
        push_case_disc(d, c.a, xc - Da / 2 - gap / 2, y, c.speed * Mb / (Ma + Mb), 0.0);
        push_case_disc(d, c.b, xc + Db / 2 + gap / 2, y, -c.speed * Ma / (Ma + Mb), 0.0);
        tc_max = std::max(tc_max, m.pair(c.a, c.b).contact_time);
      }
    }
    s.duration = double(at_least_one_step(kContactStart + 1.5 * tc_max, dt) + 10) * dt;
    s.dump_interval = dt;
    s.series_interval = s.duration;
    run_lammps(p, s, d, dir / "collisions");
    const auto frames = read_dump((dir / "collisions" / kLammpsDump).string());
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const auto& c = cases[k];
      const Placed& q = placed[k];
      const double Da = case_diameter(c.a), Db = c.b < 0 ? 0 : case_diameter(c.b);
      auto overlap = [&](const DiscState& st) {
        return c.b < 0 ? Da / 2 - st.y[q.i] : (Da + Db) / 2 - std::fabs(st.x[q.j] - st.x[q.i]);
      };
      Collision col;
      double t_in = -1, t_out = -1;
      bool touched = false;
      for (std::size_t f = 1; f < frames.size(); ++f) {
        const double prev = overlap(frames[f - 1].discs), now = overlap(frames[f].discs), t = frames[f].time;
        if (prev <= 0 && now > 0) { t_in = t - dt * now / (now - prev); touched = true; }
        if (prev > 0 && now <= 0 && touched) { t_out = t - dt * now / (now - prev); break; }
      }
      if (t_out >= 0 && !frames.empty()) {
        const DiscState& st = frames.back().discs;
        col.e = c.b < 0 ? st.vy[q.i] / c.speed : (st.vx[q.j] - st.vx[q.i]) / c.speed;
        col.tc = t_out - t_in;
      }
      r.collisions.push_back(col);
    }
    fs::remove(dir / "collisions" / kLammpsDump);
  }
  // ---- three-disc chains, as measure_chain: 10 cm/s onto two touching discs.
  {
    Scenario s = isolated_scenario(dt);
    const Model m = s.model();
    const double v = 10.0, gap = 0.01;  // cm/s, cm
    DiscState d;
    double t_end = 0;
    const auto chains = chain_cases();
    for (std::size_t k = 0; k < chains.size(); ++k) {
      const int sp = chains[k].species;
      const double D = case_diameter(sp), y = 6.0 + 8.0 * double(k);
      push_case_disc(d, sp, 20.0 - D - gap, y, v, 0.0);
      push_case_disc(d, sp, 20.0, y, 0.0, 0.0);
      push_case_disc(d, sp, 20.0 + D, y, 0.0, 0.0);
      t_end = std::max(t_end, gap / v + 20 * m.pair(sp, sp).contact_time);
    }
    s.duration = double(steps_of(t_end, dt)) * dt;  // as measure_chain runs it
    s.dump_interval = s.series_interval = s.duration;
    run_lammps(p, s, d, dir / "chains");
    const auto frames = read_dump((dir / "chains" / kLammpsDump).string());
    for (std::size_t k = 0; k < chains.size(); ++k) {
      std::array<double, 3> out{kNaN, kNaN, kNaN};
      if (!frames.empty())
        for (std::size_t j = 0; j < 3; ++j) out[j] = frames.back().discs.vx[3 * k + j] / v;
      r.chains.push_back(out);
    }
  }
  return r;
}

StatRun measure_lammps_stat_run(const LammpsPeer& p, double dt, const Scenario& scene, const DiscState& init,
                                std::uint64_t seed, const StatOptions& o, const fs::path& dir) {
  Scenario s = scene;
  s.dt = dt;
  s.seed = seed;
  // Whole sample intervals only, as measure_stat_run samples (its wall-force
  // average ends with the last sample): no short remainder row or frame.
  const std::uint64_t every = at_least_one_step(o.sample_interval, dt);
  const std::uint64_t end = at_least_one_step(o.duration, dt) / every * every;
  s.duration = double(end) * dt;
  s.dump_interval = s.series_interval = double(every) * dt;
  StatRun r;
  try {
    run_lammps(p, s, init, dir);
  } catch (const std::exception& e) {
    r.ok = false;
    r.failure = e.what();
    return r;
  }
  const Model m = s.model();
  const double t0 = double(at_least_one_step(o.equilibrate, dt)) * dt + 0.5 * dt;  // samples after the equilibration
  const auto frames = read_dump((dir / kLammpsDump).string());
  int samples = 0;
  std::array<double, kSpeciesCount> kT{};
  for (const auto& f : frames) {
    if (auto trip = check_state(f.discs, m, "lammps", guard_limits(0.0))) {
      r.ok = false;
      r.failure = describe(*trip, f.discs, f.step, f.time, "lammps");
      return r;
    }
    if (!(f.time > t0)) continue;
    const auto k = species_kinetics(f.discs, m);
    for (int sp = 0; sp < kSpeciesCount; ++sp) kT[std::size_t(sp)] += k[std::size_t(sp)].kT;
    r.gr.add(big_pair_correlation(f.discs, m.Lx, m.Ly));
    ++samples;
  }
  double pressure = 0;
  int rows = 0;
  for (const auto& row : read_series(dir / kLammpsSeries)) {
    const auto t = row.find("t"), pr = row.find("wall_pressure");
    if (t == row.end() || pr == row.end() || !(t->second > t0)) continue;
    pressure += pr->second;
    ++rows;
  }
  if (samples == 0 || rows == 0) {
    r.ok = false;
    r.failure = dir.string() + ": no sample between equilibrate and duration";
    return r;
  }
  for (int sp = 0; sp < kSpeciesCount; ++sp) r.kT[std::size_t(sp)] = kT[std::size_t(sp)] / samples;
  r.pressure = pressure / rows;
  fs::remove(dir / kLammpsDump);
  return r;
}

}  // namespace trayseg::accuracy
