// `trayseg export-lammps` (issue #7): exported decks run with LAMMPS (`lmp`,
// Debian's lammps package; $TRAYSEG_LMP picks another binary) and their
// dumps and series, read back by trayseg, agree with the physics of
// physics.md and with the reference backend:
//   - free discs: velocity amplitude and lag of eq. (5) for both species, and
//     the same response for small discs of different diameters (masses set
//     per species, not from the data file's density);
//   - head-on collisions: e = 0.800 +- 0.005 for big-big, big-small,
//     small-small and both walls, at 1 and 100 cm/s, momentum conserved, on
//     1 and 2 MPI ranks;
//   - noise only: kT_b = Gamma/mu_b = 0.714 erg, kT_s = 0.588 erg within 3%;
//   - the stripes scene (0.34, 0.30), 0.3 s: kT per species and wall pressure
//     against the reference within 3 standard errors (seed-to-seed spread of
//     the reference);
//   - the peer row of `trayseg accuracy` (app/studies/lammps_peer.hpp) measures the
//     deterministic cases as the reference does, and its cost and ensemble
//     runs give finite, stable results.
// Without `lmp` the tests that need it FAIL (CI installs it in .ci/setup).
// The deck itself and the refusals: test_export_lammps.cpp.
#include "app/io/dump.hpp"
#include "app/studies/export_lammps.hpp"
#include "tests/helpers.hpp"
#include "app/setup/initial_state.hpp"
#include "app/studies/lammps_peer.hpp"
#include "app/io/scenario.hpp"

#include "tests/app/studies/lammps_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

namespace fs = std::filesystem;

using accuracy::read_series;  // one row of series.csv per map; empty fields are left out

class Lammps : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    dir_ = empty_dir("lammps_" + name);
    lmp_ = lammps_binary();
    ASSERT_FALSE(lmp_.empty())
        << "LAMMPS is not installed: no `lmp` on PATH (and TRAYSEG_LMP is not set). "
           "Install Debian's lammps package (apt-get install lammps; .ci/setup does this in CI).";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
    else std::printf("kept %s for inspection\n", dir_.string().c_str());
  }

  // Exports SCENARIO into dir_/NAME and runs it with lmp on `np` MPI ranks
  // (through the deck's run.sh). Returns the folder.
  fs::path export_and_run(const fs::path& scenario, const std::vector<std::string>& overrides,
                          const std::string& name, int np = 1) {
    const fs::path out = dir_ / name;
    std::string err;
    const int rc = trayseg("export-lammps " + quote(scenario.string()) + sets(overrides) + " --out " +
                               quote(out.string()),
                           dir_ / (name + ".export.err"), &err);
    EXPECT_EQ(rc, 0) << err;
    if (rc != 0) return out;
    // Open MPI refuses root without these; CI runs as root.
    const std::string env = "LMP=" + quote(lmp_) +
                            " OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 ";
    const int lrc = shell(env + "sh " + quote((out / kLammpsRunScript).string()) + " " + std::to_string(np) +
                          " >" + quote((out / "screen.txt").string()) + " 2>&1");
    EXPECT_EQ(lrc, 0) << "lmp failed in " << out << ":\n" << read_text(out / "screen.txt").substr(0, 4000);
    return out;
  }

  // Runs SCENARIO on the reference backend (trayseg run, one thread, no video).
  fs::path run_reference(const fs::path& scenario, const std::vector<std::string>& overrides,
                         const std::string& name) {
    const fs::path out = dir_ / name;
    std::string err;
    const int rc = trayseg("run " + quote(scenario.string()) + sets(overrides) + " --out " +
                               quote(out.string()) + " --threads 1 --no-video --no-progress",
                           dir_ / (name + ".run.err"), &err);
    EXPECT_EQ(rc, 0) << err;
    return out;
  }

  fs::path dir_;
  std::string lmp_;
};

// ---------------------------------------------------------------------------
// Free discs (no noise): eq. (5) and the masses. One big disc and two small
// ones of 0.5 and 0.9 cm start on their steady orbit u(0) = -U sin(lag), far
// apart; four periods sampled 200 times each.

TEST_F(Lammps, FreeDiscsFollowEquationFive) {
  const Model paper = paper_model(6e-6, true, false);
  DiscState d;
  const double diam[3] = {1.0, 0.5, 0.9};
  const int species[3] = {0, 1, 1};
  for (int k = 0; k < 3; ++k) {
    const double tau = paper.species[species[k]].mass / paper.species[species[k]].drag;
    const FreeResponse r = free_response(paper.drive, tau);
    add_disc(d, species[k], diam[k], 10.0 + 10.0 * k, 10.0, r.velocity(0.0), 0.0);
  }
  {
    std::ofstream f(dir_ / "init.lammpstrj");
    write_dump_frame(f, 0.0, 0, 40.0, 20.0, d);
  }
  const double period = 1.0 / 12.0;
  write_text(dir_ / "free.toml",
             "[run]\nduration = " + std::to_string(4 * period) + "\ndt = 6e-6\ndump_interval = " +
                 std::to_string(period / 200) + "\nseries_interval = 0.1\n[noise]\nGamma = 0.0\n"
                 "[init]\nkind = \"file\"\nfile = " + quote(( dir_ / "init.lammpstrj").string()) + "\n");
  // (TOML literal strings use single quotes, as quote() does.)
  const fs::path lmp = export_and_run(dir_ / "free.toml", {}, "lammps");
  const fs::path ref = run_reference(dir_ / "free.toml", {}, "reference");
  ASSERT_FALSE(HasFailure());

  struct Expect {
    double v_amp, lag_deg;  // physics.md
  };
  const Expect expect[2] = {{0.336, 89.8}, {13.45, 81.5}};
  double amp[2][3] = {}, lag[2][3] = {};
  for (int b = 0; b < 2; ++b) {
    const auto frames = read_dump(((b == 0 ? lmp : ref) / "dump.lammpstrj").string());
    ASSERT_GT(frames.size(), 700u);
    for (int k = 0; k < 3; ++k) {
      std::vector<double> t, v;
      for (const auto& f : frames) {
        ASSERT_EQ(f.discs.size(), 3u);
        t.push_back(f.time);
        v.push_back(f.discs.vx[std::size_t(k)]);
      }
      const Fit fit = fit_sinusoid(t, v, paper.drive.omega());
      amp[b][k] = fit.amplitude;
      lag[b][k] = fit.lag * 180 / kPi;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const int sp = species[k];
    const double tau = paper.species[sp].mass / paper.species[sp].drag;
    const FreeResponse exact = free_response(paper.drive, tau);
    std::printf("measured: free %s disc D = %g cm: LAMMPS %.5f cm/s, lag %.4f deg; reference %.5f cm/s, "
                "lag %.4f deg; eq. (5) %.5f cm/s, %.4f deg\n",
                sp == 0 ? "big" : "small", diam[k], amp[0][k], lag[0][k], amp[1][k], lag[1][k],
                exact.velocity_amplitude, exact.lag * 180 / kPi);
    EXPECT_NEAR(amp[0][k], expect[sp].v_amp, 0.005 * expect[sp].v_amp);
    EXPECT_NEAR(lag[0][k], expect[sp].lag_deg, 0.005 * expect[sp].lag_deg);
    EXPECT_NEAR(amp[0][k], exact.velocity_amplitude, 1e-3 * exact.velocity_amplitude);
    EXPECT_NEAR(lag[0][k], exact.lag * 180 / kPi, 0.06);  // 1e-3 rad
    EXPECT_NEAR(amp[0][k], amp[1][k], 1e-3 * amp[1][k]) << "LAMMPS vs reference";
    EXPECT_NEAR(lag[0][k], lag[1][k], 0.06) << "LAMMPS vs reference";
  }
  // Two small discs of different diameters: one mass, one response.
  EXPECT_NEAR(amp[0][1], amp[0][2], 1e-6 * amp[0][2]);
  EXPECT_NEAR(lag[0][1], lag[0][2], 1e-6);
}

// ---------------------------------------------------------------------------
// Head-on collisions, all in one run: drag ~ 0, no drive, no noise. Pairs
// (big-big, big-small, small-small) approach along x with zero total
// momentum; single discs fall on the bottom wall and rise to the top wall.

struct CollisionCase {
  std::string name;
  std::size_t i, j;  // discs (j = i for a wall)
  int wall;          // 0 pair, -1 bottom, +1 top
  double v;          // approach speed (cm/s)
};

DiscState collision_state(const Model& m, std::vector<CollisionCase>& cases) {
  DiscState d;
  const double gap = 0.01;  // cm between the surfaces at t = 0
  const double Ly = 20.0;
  const char* nm[2] = {"big", "small"};
  for (double v : {1.0, 100.0}) {
    const double x0 = v < 10 ? 4.0 : 24.0;  // two halves of the tray, 20 cm apart
    double y = 4.0;
    for (auto [a, b] : {std::pair{0, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
      const double Da = a == 0 ? 1.0 : 0.7, Db = b == 0 ? 1.0 : 0.7;
      const double Ma = m.species[a].mass, Mb = m.species[b].mass;
      const std::size_t i = d.size();
      add_disc(d, a, Da, x0 + 6 - Da / 2 - gap / 2, y, v * Mb / (Ma + Mb), 0.0);
      add_disc(d, b, Db, x0 + 6 + Db / 2 + gap / 2, y, -v * Ma / (Ma + Mb), 0.0);
      cases.push_back({std::string(nm[a]) + "-" + nm[b], i, i + 1, 0, v});
      y += 4.0;
    }
    for (int sp = 0; sp < 2; ++sp) {
      const double D = sp == 0 ? 1.0 : 0.7;
      const double x = x0 + 3.0 + 10.0 * sp;
      std::size_t i = d.size();
      add_disc(d, sp, D, x, D / 2 + gap, 0.0, -v);
      cases.push_back({std::string(nm[sp]) + "-bottom wall", i, i, -1, v});
      i = d.size();
      add_disc(d, sp, D, x, Ly - D / 2 - gap, 0.0, v);
      cases.push_back({std::string(nm[sp]) + "-top wall", i, i, +1, v});
    }
  }
  return d;
}

class LammpsRestitution : public Lammps, public ::testing::WithParamInterface<int> {};

TEST_P(LammpsRestitution, PairsAndWallsAtPointEight) {
  const int np = GetParam();
  const Model m = paper_model(6e-6, false, false);
  std::vector<CollisionCase> cases;
  const DiscState d = collision_state(m, cases);
  {
    std::ofstream f(dir_ / "init.lammpstrj");
    write_dump_frame(f, 0.0, 0, 40.0, 20.0, d);
  }
  // 0.03 s: the slowest case (1 cm/s, big-big) touches after 10 ms and
  // parts 5 ms later; drag 1e-12 g/s leaves the velocities alone.
  write_text(dir_ / "collide.toml",
             "[run]\nduration = 0.03\ndt = 6e-6\ndump_interval = 0.03\nseries_interval = 0.03\n"
             "[tray]\namplitude = 0.0\n[noise]\nGamma = 0.0\n"
             "[species.big]\ndrag = 1e-12\n[species.small]\ndrag = 1e-12\n"
             "[init]\nkind = \"file\"\nfile = " + quote((dir_ / "init.lammpstrj").string()) + "\n");
  const fs::path lmp = export_and_run(dir_ / "collide.toml", {}, "lammps", np);
  const fs::path ref = run_reference(dir_ / "collide.toml", {}, "reference");
  ASSERT_FALSE(HasFailure());
  const auto fl = read_dump((lmp / "dump.lammpstrj").string());
  const auto fr = read_dump((ref / "dump.lammpstrj").string());
  ASSERT_EQ(fl.size(), 2u);
  ASSERT_EQ(fr.size(), 2u);
  EXPECT_NEAR(fl[1].time, 0.03, 1e-12);
  auto restitution = [&](const DiscState& s, const CollisionCase& c) {
    if (c.wall != 0) return -s.vy[c.i] / (c.wall < 0 ? -c.v : c.v);
    return (s.vx[c.j] - s.vx[c.i]) / c.v;
  };
  for (const auto& c : cases) {
    const double el = restitution(fl[1].discs, c), er = restitution(fr[1].discs, c);
    std::printf("measured: %d rank(s): %s at %g cm/s: e = %.5f (LAMMPS), %.5f (reference)\n", np,
                c.name.c_str(), c.v, el, er);
    EXPECT_NEAR(el, 0.800, 0.005) << c.name << " at " << c.v << " cm/s";
    EXPECT_NEAR(el, er, 0.002) << c.name << " at " << c.v << " cm/s";
    if (c.wall == 0) {
      // Zero total momentum before, so after: this weighs the two species.
      const auto& s = fl[1].discs;
      const double p = m.species[s.species[c.i]].mass * s.vx[c.i] + m.species[s.species[c.j]].mass * s.vx[c.j];
      const double scale = m.species[s.species[c.j]].mass * c.v;
      EXPECT_LT(std::abs(p), 1e-6 * scale) << c.name << ": momentum " << p;
    } else {
      EXPECT_NEAR(fl[1].discs.vx[c.i], 0.0, 1e-12) << c.name << ": frictionless wall";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Ranks, LammpsRestitution, ::testing::Values(1, 2),
                         [](const auto& info) { return "np" + std::to_string(info.param); });

// ---------------------------------------------------------------------------
// Noise only (A = 0): M <v_a^2> = Gamma / mu per species, as test_noise.cpp
// for the reference. 2000 tiny discs (0.01 cm) per species on a 200 x 300 cm
// tray practically never meet, and start 76 cm from the walls, 6 diffusion
// lengths of the 46 s run (sqrt(2 kT/mu t) <= 15 cm): a wall contact at this
// step (v dt > D/2) would let a disc through, which LAMMPS's fixed boundary
// loses. contact.kn is lowered to 2e3 g/s^2 so that dt = 4e-3 s is a stable
// contact step; a 2 cm neighbour skin keeps the list rebuilds (and LAMMPS's
// bins, half the cutoff wide) few. LAMMPS's velocity Verlet with fix langevin keeps the
// full-step velocity variance of a free disc at kT/M at any dt. Eight samples
// one tau_b apart after 5 tau_b.

TEST_F(Lammps, NoiseOnlyTemperatures) {
  const Model paper = paper_model(4e-3, false, true);
  const double tau_b = paper.species[0].mass / paper.species[0].drag;
  DiscState d;
  const int per_species = 2000, per_row = 66;
  for (int k = 0; k < 2 * per_species; ++k)
    add_disc(d, k % 2, 0.01, 1.0 + 3.0 * (k % per_row), 76.0 + 2.4 * (k / per_row), 0.0, 0.0);
  {
    std::ofstream f(dir_ / "init.lammpstrj");
    write_dump_frame(f, 0.0, 0, 200.0, 300.0, d);
  }
  char toml[1024];
  std::snprintf(toml, sizeof toml,
                "[run]\nduration = %.17g\ndt = 4e-3\ndump_interval = %.17g\nseries_interval = %.17g\nseed = 12345\n"
                "[tray]\nLx = 200.0\nLy = 300.0\namplitude = 0.0\n[contact]\nkn = 2e3\n[reference]\nskin = 2.0\n"
                "[init]\nkind = \"file\"\nfile = %s\n",
                13 * tau_b, tau_b, tau_b, quote((dir_ / "init.lammpstrj").string()).c_str());
  write_text(dir_ / "noise.toml", toml);
  const fs::path lmp = export_and_run(dir_ / "noise.toml", {}, "lammps");
  ASSERT_FALSE(HasFailure());
  const auto frames = read_dump((lmp / "dump.lammpstrj").string());
  ASSERT_EQ(frames.size(), 14u);
  EnergyMoments mo;
  for (std::size_t f = 6; f < frames.size(); ++f) mo.add(frames[f].discs, paper);  // t >= 5 tau_b
  for (int sp = 0; sp < 2; ++sp) {
    const double mean = mo.mean(sp);
    // Samples tau_b apart are correlated by e^-2 at most (big): variance x 1.31.
    const double err = std::sqrt(1.31 * mo.variance(sp) / mo.count[sp]);
    const double expect = paper.Gamma / paper.species[sp].drag;
    std::printf("measured: LAMMPS noise only, %s: M<v^2> = %.4f +- %.4f erg (Gamma/mu = %.4f, %+.2f%%)\n",
                sp == 0 ? "big" : "small", mean, err, expect, 100 * (mean / expect - 1));
    EXPECT_LT(err, 0.01 * expect) << "the sample is too small for a 3% test";
    EXPECT_NEAR(mean, expect, 0.03 * expect) << mean << " +- " << err;
  }
  EXPECT_NEAR(paper.Gamma / paper.species[0].drag, 0.714, 0.001);
  EXPECT_NEAR(paper.Gamma / paper.species[1].drag, 0.588, 0.001);
  // The series' kT (about the species mean) follows the same law.
  const auto rows = read_series(lmp / "series.csv");
  ASSERT_EQ(rows.size(), 14u);
  EXPECT_NEAR(rows.back().at("kT_small"), paper.Gamma / paper.species[1].drag,
              0.05 * paper.Gamma / paper.species[1].drag);
}

// ---------------------------------------------------------------------------
// The stripes scene, shortened: 0.3 s of (Phi_s, Phi_b) = (0.34, 0.30) from
// one initial state (trayseg's mixed packing, seed 1, stored as a dump so that
// run.seed changes the noise only). kT_big, kT_small (series rows) and the
// wall pressure, averaged over 0.05 s < t <= 0.3 s, against the reference;
// the error bar is the seed-to-seed spread of four reference runs.

TEST_F(Lammps, StripesTemperaturesAndWallPressure) {
  const std::vector<std::string> shorten = {"run.duration=0.3", "run.series_interval=0.01",
                                            "run.dump_interval=0.3"};
  Scenario s = load_scenario(kStripes, shorten);
  const DiscState init = build_initial_state(s);
  ASSERT_EQ(init.size(), 993u);
  {
    std::ofstream f(dir_ / "init.lammpstrj");
    write_dump_frame(f, 0.0, 0, s.Lx, s.Ly, init);
  }
  s.init_kind = "file";
  s.init_file = (dir_ / "init.lammpstrj").string();
  s.big.area_fraction.reset();
  s.small.area_fraction.reset();
  write_text(dir_ / "stripes_short.toml", s.to_toml());

  const char* keys[3] = {"kT_big", "kT_small", "wall_pressure"};
  // Rows every 0.010002 s (1667 steps) and one at 0.3 s, in both outputs.
  auto window_means = [&](const fs::path& folder) {
    std::array<double, 3> m{};
    int n = 0;
    for (const auto& row : read_series(folder / "series.csv")) {
      if (!(row.at("t") > 0.055)) continue;
      for (int k = 0; k < 3; ++k) m[std::size_t(k)] += row.at(keys[k]);
      ++n;
    }
    EXPECT_EQ(n, 25) << folder;
    for (double& x : m) x /= std::max(n, 1);
    return m;
  };
  const fs::path lmp = export_and_run(dir_ / "stripes_short.toml", {}, "lammps");
  ASSERT_FALSE(HasFailure());
  const auto L = window_means(lmp);
  const int seeds = 4;
  std::vector<std::array<double, 3>> R;
  for (int k = 1; k <= seeds; ++k) {
    const fs::path ref = run_reference(dir_ / "stripes_short.toml", {"run.seed=" + std::to_string(k)},
                                       "reference_seed" + std::to_string(k));
    ASSERT_FALSE(HasFailure());
    R.push_back(window_means(ref));
  }
  for (int k = 0; k < 3; ++k) {
    double mean = 0, var = 0;
    for (const auto& r : R) mean += r[std::size_t(k)] / seeds;
    for (const auto& r : R) var += std::pow(r[std::size_t(k)] - mean, 2) / (seeds - 1);
    // One LAMMPS run against the mean of `seeds` reference runs.
    const double err = std::sqrt(var * (1.0 + 1.0 / seeds));
    std::printf("measured: stripes 0.3 s, <%s> over 0.05-0.3 s: LAMMPS %.4f, reference %.4f "
                "(seed spread %.4f, %d seeds), difference %+.4f +- %.4f (%+.1f sigma)\n",
                keys[k], L[std::size_t(k)], mean, std::sqrt(var), seeds, L[std::size_t(k)] - mean, err,
                (L[std::size_t(k)] - mean) / err);
    EXPECT_GT(err, 0) << keys[k];
    EXPECT_LT(err, 0.1 * mean) << keys[k] << ": the error bar is too wide to test anything";
    EXPECT_LT(std::abs(L[std::size_t(k)] - mean), 3 * err) << keys[k];
  }
}

// ---------------------------------------------------------------------------
// The LAMMPS peer row of `trayseg accuracy`: its deterministic measurements
// (free discs, 25 head-on collisions, chains), made from LAMMPS dumps,
// against the same measurements on the reference backend at the same dt;
// the cost and one ensemble run of the stripes scene.

TEST_F(Lammps, AccuracyPeerRowMeasuresAsTheReference) {
  using namespace trayseg::accuracy;
  const double dt = 6e-6;
  const LammpsPeer peer{lmp_, dir_};
  const Deterministic L = measure_lammps_deterministic(peer, dt, dir_ / "det");
  const Deterministic R = measure_deterministic(Setting{"reference", dt, 0, 0});
  for (int sp = 0; sp < 2; ++sp) {
    const auto &l = L.free[std::size_t(sp)], &r = R.free[std::size_t(sp)];
    std::printf("measured: peer free %s: LAMMPS v %.6f cm/s lag %.6f rad, x %.6f cm; reference %.6f, %.6f, %.6f\n",
                sp == 0 ? "big" : "small", l.v_amp, l.v_lag, l.x_amp, r.v_amp, r.v_lag, r.x_amp);
    EXPECT_NEAR(l.v_amp, r.v_amp, 1e-3 * r.v_amp);
    EXPECT_NEAR(l.x_amp, r.x_amp, 1e-3 * r.x_amp);
    EXPECT_NEAR(l.v_lag, r.v_lag, 1e-3);
    EXPECT_NEAR(l.x_lag, r.x_lag, 1e-3);
  }
  const auto cases = collision_cases();
  ASSERT_EQ(L.collisions.size(), cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto &l = L.collisions[k], &r = R.collisions[k];
    std::printf("measured: peer %s: e LAMMPS %.5f reference %.5f; t_c %.5f ms vs %.5f ms\n", cases[k].name().c_str(),
                l.e, r.e, 1e3 * l.tc, 1e3 * r.tc);
    EXPECT_NEAR(l.e, r.e, 0.003) << cases[k].name();
    EXPECT_NEAR(l.tc, r.tc, 0.005 * r.tc) << cases[k].name();
  }
  ASSERT_EQ(L.chains.size(), R.chains.size());
  for (std::size_t k = 0; k < L.chains.size(); ++k)
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(L.chains[k][j], R.chains[k][j], 0.01) << "chain " << k << " disc " << j;

  Scenario scene = load_scenario(kStripes, {});
  const DiscState init = build_initial_state(scene);
  const Cost c = measure_lammps_cost(peer, dt, scene, init, 0.5, dir_ / "cost");
  std::printf("measured: peer cost: %.3g particle-steps/s, %.3g wall s per simulated s\n", c.particle_steps_per_s,
              c.wall_per_sim_s);
  EXPECT_TRUE(c.stable);
  EXPECT_TRUE(std::isfinite(c.particle_steps_per_s));
  EXPECT_GT(c.particle_steps_per_s, 0.0);  // measured (how fast is the benchmark's question, not a test's)
  EXPECT_NEAR(c.particle_steps_per_s * c.wall_per_sim_s * dt, double(init.size()), 1e-6 * double(init.size()));

  StatOptions o;
  o.duration = 0.21;  // not a whole number of 0.05 s intervals: the last 0.01 s is not sampled
  o.equilibrate = 0.05;
  o.sample_interval = 0.05;
  const StatRun st = measure_lammps_stat_run(peer, dt, scene, init, 1, o, dir_ / "stat");
  ASSERT_TRUE(st.ok) << st.failure;
  const StatRun rs = measure_stat_run(Setting{"reference", dt, 0, 0}, scene.model(), init, o);
  ASSERT_TRUE(rs.ok) << rs.failure;
  std::printf("measured: peer stat run: kT %.4f %.4f erg, pressure %.4f dyn/cm; reference %.4f %.4f, %.4f\n", st.kT[0],
              st.kT[1], st.pressure, rs.kT[0], rs.kT[1], rs.pressure);
  EXPECT_EQ(st.gr.frames, rs.gr.frames) << "the same sample times (0.1, 0.15, 0.2 s)";
  EXPECT_EQ(st.gr.frames, 3u);
  // One seed each, different noise: within 25% (the seed spread of 0.05-0.3 s
  // averages is about 5% for kT and pressure, StripesTemperaturesAndWallPressure).
  for (int sp = 0; sp < 2; ++sp) EXPECT_NEAR(st.kT[std::size_t(sp)], rs.kT[std::size_t(sp)], 0.25 * rs.kT[std::size_t(sp)]);
  EXPECT_NEAR(st.pressure, rs.pressure, 0.25 * rs.pressure);
}

}  // namespace
}  // namespace trayseg::test
