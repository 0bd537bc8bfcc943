#include "app/studies/depletion.hpp"

#include "physics/analysis/analysis.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/analysis/observables.hpp"
#include "app/util/parallel.hpp"
#include "render/plot.hpp"
#include "app/driver/backend_factory.hpp"
#include "app/driver/run.hpp"
#include "app/driver/simulation.hpp"
#include "app/io/output_folder.hpp"
#include "app/studies/study_sampler.hpp"
#include "app/util/format.hpp"
#include "physics/analysis/moments.hpp"
#include "physics/model/noise.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace trayseg {

namespace fs = std::filesystem;

std::vector<double> parse_gaps(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return ScenarioError("--gaps '" + text + "': " + why +
                         "; allowed: first:step:last (cm, step > 0) or a comma list of gaps >= 0 (cm)");
  };
  auto number = [&](const std::string& t) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      throw bad("'" + t + "' is not a number");
    }
    if (used != t.size() || !std::isfinite(v)) throw bad("'" + t + "' is not a number");
    return v;
  };
  std::vector<double> g;
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() != 3) throw bad("a range has three parts");
    const double a = number(parts[0]), step = number(parts[1]), b = number(parts[2]);
    if (!(step > 0) || b < a) throw bad("need step > 0 and last >= first");
    const double n = std::floor((b - a) / step + 1e-3);
    if (n > 10000) throw bad("more than 10000 gaps");
    for (int k = 0; k <= int(n); ++k) g.push_back(a + k * step);
  } else {
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ',');) g.push_back(number(p));
  }
  if (g.size() < 2) throw bad("need at least two gaps");
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g[k] < 0) throw bad("gaps must be >= 0");
    if (k > 0 && !(g[k] > g[k - 1])) throw bad("gaps must increase");
  }
  return g;
}

namespace {

struct GapResult {
  double force = 0, force_err = 0;  // dyn
  double kT_small = 0;              // measured kT of the bath, mean of the block-end samples (erg)
  std::size_t small_discs = 0;
  Outcome outcome;                  // how its run ended (not ok: the driver's message, as `trayseg run` prints it)
};

// The line-of-centres force of one block from its diagnostics (dyn).
// Throws std::runtime_error: the driver ends the run with that message.
double block_force(const DiscState& init, const Diagnostics& d, double Lx) {
  double f[2][2] = {{0, 0}, {0, 0}};
  int found = 0;
  for (std::size_t q = 0; q < d.fixed_index.size(); ++q)
    if (d.fixed_index[q] < 2) {
      f[d.fixed_index[q]][0] = d.fixed_force_x[q];
      f[d.fixed_index[q]][1] = d.fixed_force_y[q];
      ++found;
    }
  if (found != 2) throw std::runtime_error("the backend did not report the forces on both fixed discs");
  const double F =
      line_of_centres_force(init.x[0], init.y[0], init.x[1], init.y[1], f[0][0], f[0][1], f[1][0], f[1][1], Lx);
  if (!std::isfinite(F))
    throw std::runtime_error("the force between the fixed discs is not finite (the integration blew up; a smaller "
                             "run.dt fixes this)");
  return F;
}

// The seed of the gap's run (depletion.hpp): the gap in whole nanometres.
std::uint64_t gap_seed(std::uint64_t seed, double gap_cm) {
  return derived_seed(seed, std::uint64_t(std::llround(gap_cm * 1e7)));
}

// One gap: equilibrate, then `blocks` blocks of run.duration / blocks,
// each sampled at its end; the driver's guard checks the run as `trayseg run`'s.
GapResult run_gap(Scenario s, double gap, double equilibrate, int blocks) {
  GapResult r;
  s.seed = gap_seed(s.seed, gap);
  const DiscState init = build_fixed_pair_state(s, gap);
  r.small_discs = init.size() - 2;
  Simulation sim(make_backend(s, init, 1), study_options(guard_limits(s.init_max_overlap)));
  r.outcome = sim.start();
  if (!r.outcome.ok()) return r;
  const std::uint64_t eq = sim.steps(equilibrate);
  const std::uint64_t per_block = std::max<std::uint64_t>(1, sim.steps(s.duration / blocks));
  const std::uint64_t end = eq + std::uint64_t(blocks) * per_block;
  std::vector<double> force;  // per block (dyn)
  GridSampler blocks_end(eq, per_block, end, /*diagnostics=*/true, [&](const Frame& f) {
    if (f.step == eq) return;  // the equilibration's diagnostics: discarded
    force.push_back(block_force(init, *f.diagnostics, s.Lx));
    r.kT_small += species_kinetics(*f.state, sim.model())[1].kT / blocks;
  });
  sim.attach(blocks_end);
  r.outcome = sim.run_until(end);
  if (!r.outcome.ok()) return r;
  const Moments m = moments(force);
  r.force = m.mean;
  r.force_err = m.sem;
  return r;
}

// A gap whose run did not complete ends the command as `trayseg run` ends a
// failed run: "error: " + the driver's message on stderr, depletion.json
// with status "failed", exit 1.
int fail(const fs::path& out, const Scenario& s, double gap, const Outcome& r) {
  nlohmann::ordered_json j;
  j["scenario"] = s.source;
  j["backend"] = s.backend;
  j["status"] = "failed";
  j["failure"] = r.message;
  nlohmann::ordered_json d = {{"gap_cm", gap}, {"step", r.step}, {"time", r.time}, {"backend", s.backend}};
  if (r.trip) {
    d["disc"] = r.trip->disc;
    d["dump_id"] = r.trip->disc + 1;
    d["what"] = r.trip->what;
    d["likely_cause"] = r.trip->cause;
  }
  j["failure_details"] = d;
  std::ofstream(out / "depletion.json") << j.dump(2) << "\n";
  std::cerr << "error: " << r.message << "\n";
  std::cerr << "the run of gap " << gap << " cm failed (status \"failed\" in " << (out / "depletion.json").string()
            << "); no depletion.csv\n";
  return r.exit_code();
}

std::string figure_script(double Ds) {
  std::ostringstream g;
  g << "# depletion.png from depletion.csv (trayseg depletion); redraw with: gnuplot depletion.gp\n"
       "set terminal pngcairo size 900,800 font 'sans,11'\n"
       "set output 'depletion.png'\n"
       "set datafile separator ','\n"
       "set key top right\n"
       "set multiplot layout 2,1 title 'Two fixed big discs in small discs: mean force and potential'\n"
       "set grid\n"
       "set xlabel 'surface gap r (cm)'\n"
       "set ylabel 'F (dyn), > 0 repulsive'\n"
       "set arrow 1 from "
    << Ds << ", graph 0 to " << Ds
    << ", graph 1 nohead dt 2 lc rgb '#888888'\n"
       "set label 1 'r = D_s' at "
    << Ds
    << ", graph 0.92 offset 0.5,0\n"
       "plot 'depletion.csv' skip 1 using 1:2:3 with yerrorlines pt 7 ps 0.6 lc rgb '#0072B2' title 'F(r)', "
       "0 with lines lc rgb 'black' notitle\n"
       "set ylabel 'V / kT,  kT = Gamma / mu_s'\n"
       "plot 'depletion.csv' skip 1 using 1:4:5 with yerrorlines pt 7 ps 0.6 lc rgb '#D55E00' title 'V(r) / kT', "
       "0 with lines lc rgb 'black' notitle\n"
       "unset multiplot\n";
  return g.str();
}

}  // namespace

int depletion_command(const DepletionOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  Scenario s;
  std::vector<double> gaps;
  const fs::path out = o.out.empty() ? fs::path("runs") / ("depletion_" + fs::path(o.scenario).stem().string())
                                     : fs::path(o.out);
  try {
    if (!(o.equilibrate >= 0)) throw ScenarioError("--equilibrate: must be >= 0 (s)");
    if (o.blocks < 2) throw ScenarioError("--blocks: must be >= 2");
    gaps = parse_gaps(o.gaps);
    s = load_for_output(o.scenario, o.overrides, out, o.force, /*out_given=*/!o.out.empty(),
                        ResourceOptions{1, {}, /*runs=*/false, 0});
    // Refuse bad gaps before any work: the largest must leave room on the tray.
    (void)build_fixed_pair_state(s, gaps.back());
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
  fs::create_directories(out);
  std::ofstream(out / "scenario.toml") << s.to_toml();

  const int workers = std::max(1, std::min<int>(resolve_threads(o.threads), int(gaps.size())));
  std::vector<GapResult> res(gaps.size());
  parallel_for(
      gaps.size(), workers,
      [&](std::size_t k) {
        try {
          res[k] = run_gap(s, gaps[k], o.equilibrate, o.blocks);
        } catch (const std::exception& e) {  // before its run started (the packing, the backend)
          res[k].outcome.status = Outcome::Status::Error;
          res[k].outcome.message = "gap " + format_number(gaps[k], "%g") + " cm: " + e.what();
        }
      },
      [&](std::size_t k, std::size_t d) {
        const double wall = std::chrono::duration<double>(clock::now() - t0).count();
        if (o.progress && res[k].outcome.ok())
          std::fprintf(stderr, "depletion: gap %.3f cm: F = %+.4f +- %.4f dyn  (%zu/%zu, %.0f s)\n", gaps[k],
                       res[k].force, res[k].force_err, d, gaps.size(), wall);
        else if (o.progress)
          std::fprintf(stderr, "depletion: gap %.3f cm: failed at step %llu  (%zu/%zu, %.0f s)\n", gaps[k],
                       static_cast<unsigned long long>(res[k].outcome.step), d, gaps.size(), wall);
      });
  for (std::size_t k = 0; k < gaps.size(); ++k)  // the first failed gap in --gaps order
    if (!res[k].outcome.ok()) return fail(out, s, gaps[k], res[k].outcome);

  std::vector<double> F(gaps.size()), var_v(gaps.size(), 0.0);
  for (std::size_t k = 0; k < gaps.size(); ++k) F[k] = res[k].force;
  const std::vector<double> V = potential_from_mean_force(gaps, F);
  // Var V_k = sum_j w_j^2 var F_j, with the trapezoid weights of [r_k, r_max].
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    std::vector<double> w(gaps.size(), 0.0);
    for (std::size_t j = k; j + 1 < gaps.size(); ++j) {
      const double h = 0.5 * (gaps[j + 1] - gaps[j]);
      w[j] += h;
      w[j + 1] += h;
    }
    for (std::size_t j = k; j < gaps.size(); ++j) var_v[k] += w[j] * w[j] * res[j].force_err * res[j].force_err;
  }
  const double kT = s.Gamma / s.small.drag;  // erg
  double kT_measured = 0;                     // the bath's, mean over the gaps (erg)
  for (const auto& r : res) kT_measured += r.kT_small / double(res.size());
  {
    std::ofstream csv(out / "depletion.csv");
    csv << "gap_cm,force_dyn,force_err_dyn,V_over_kT,V_err_over_kT,small_discs,kT_small_measured_erg,"
           "V_over_kT_bath,V_err_over_kT_bath\n";
    char buf[256];
    for (std::size_t k = 0; k < gaps.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.6g,%.6g,%.6g,%.6g,%.6g,%zu,%.6g,%.6g,%.6g\n", gaps[k], F[k],
                    res[k].force_err, V[k] / kT, std::sqrt(var_v[k]) / kT, res[k].small_discs, res[k].kT_small,
                    V[k] / kT_measured, std::sqrt(var_v[k]) / kT_measured);
      csv << buf;
    }
  }
  std::size_t kmax = 0, kmin = 0;
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    if (V[k] > V[kmax]) kmax = k;
    if (V[k] < V[kmin]) kmin = k;
  }
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  nlohmann::ordered_json j;
  j["scenario"] = s.source;
  j["backend"] = s.backend;
  j["status"] = "completed";
  j["kT_erg"] = kT;
  // Inelastic collisions (e < 1) cool the dense bath below Gamma/mu_s.
  j["kT_small_measured_erg"] = kT_measured;
  j["small_diameter_cm"] = s.small.diameter;
  j["V0_gap_cm"] = gaps.front();  // V0: V at the smallest gap, the paper's V(0)
  j["V0_over_kT"] = V.front() / kT;
  j["V0_err_over_kT"] = std::sqrt(var_v.front()) / kT;
  j["V_max_over_kT"] = V[kmax] / kT;
  j["V_max_gap_cm"] = gaps[kmax];
  j["V_min_over_kT"] = V[kmin] / kT;
  j["V_min_gap_cm"] = gaps[kmin];
  // The same in units of the bath's measured kT (the mean over the gaps).
  j["V0_over_kT_bath"] = V.front() / kT_measured;
  j["V0_err_over_kT_bath"] = std::sqrt(var_v.front()) / kT_measured;
  j["V_max_over_kT_bath"] = V[kmax] / kT_measured;
  j["V_min_over_kT_bath"] = V[kmin] / kT_measured;
  j["paper"] = "V has a maximum near r = D_s = 0.7 cm; |V(0)| / kT < 1 (Fig. 2)";
  j["gaps"] = gaps.size();
  j["equilibrate_s"] = o.equilibrate;
  j["average_s"] = s.duration;
  j["blocks"] = o.blocks;
  j["dt"] = s.backend_dt();
  j["concurrent_gaps"] = workers;
  j["wall_time"] = wall;
  std::ofstream(out / "depletion.json") << j.dump(2) << "\n";
  const PlotResult p = gnuplot_figure(out, "depletion", figure_script(s.small.diameter));
  if (!p.ok) std::cerr << "warning: no depletion.png: " << p.message << "\n";
  std::cerr << "wrote " << out.string() << "/{depletion.csv,depletion.json" << (p.ok ? ",depletion.png" : "")
            << ",scenario.toml}: V max " << V[kmax] / kT << " kT at r = " << gaps[kmax] << " cm, V(" << gaps.front()
            << " cm) = " << V.front() / kT << " kT (the smallest gap; the paper's V(0))\n";
  return kExitOk;
}

}  // namespace trayseg
