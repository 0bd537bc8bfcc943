// Box2D backend (issue 3): the targets of physics.md that an impulse solver
// can meet (free disc, restitution, temperature, seam, momentum, containment),
// and one place where it must differ from the spring-dashpot reference.
// Every suite name starts with Box2D so that --gtest_filter='*Box2D*' runs
// exactly these.
#include "physics/reference/reference_backend.hpp"
#include "physics/box2d/box2d_backend.hpp"
#include "tests/helpers.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/reference/neighbor_list.hpp"
#include "app/io/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <random>
#include <string>

namespace trayseg::test {
namespace {

std::unique_ptr<Backend> box2d(const Model& m, const DiscState& d, const Box2DOptions& o = {}) {
  return make_box2d_backend(m, d, o);
}

// ---------------------------------------------------------------------------
// Free disc on the tray (eq. 5).

struct FreeExpect {
  int species;
  double v_amp, x_amp, lag_deg;  // physics.md
};

// A free disc of one species, started at x0 on a tray of length Lx, run at
// dt with the drive: the fitted velocity and displacement sinusoids.
struct FreeRun {
  Fit v, x;
};

FreeRun free_disc(int species, double dt, double x0, double Lx, const Box2DOptions& o = {}) {
  Model m = paper_model(dt, true, false);
  m.Lx = Lx;
  DiscState d;
  add_disc(d, species, species == 0 ? 1.0 : 0.7, x0, 10.0, 0.0, 0.0);
  auto b = box2d(m, d, o);
  const double tau = m.species[species].mass / m.species[species].drag;
  b->advance(std::uint64_t(std::ceil(12 * tau / dt)));  // start-up transient: 12 tau
  const double w = m.drive.omega(), period = 1.0 / m.drive.frequency;
  const std::uint64_t per_sample = std::max<std::uint64_t>(1, std::uint64_t(period / 200 / dt));
  std::vector<double> t, vx, x;
  DiscState s;
  double x_prev = 0, unwrap = 0;
  for (int k = 0; k < 800; ++k) {
    b->advance(per_sample);
    b->read_state(s);
    if (k > 0 && s.x[0] - x_prev > Lx / 2) unwrap -= Lx;
    if (k > 0 && s.x[0] - x_prev < -Lx / 2) unwrap += Lx;
    x_prev = s.x[0];
    t.push_back(b->time());
    vx.push_back(s.vx[0]);
    x.push_back(s.x[0] + unwrap);
  }
  return {fit_sinusoid(t, vx, w), fit_sinusoid(t, x, w)};
}

class Box2DFreeDisc : public ::testing::TestWithParam<std::tuple<FreeExpect, double, double>> {};

// At the tray centre (x_w = 0, finest float positions) and near the seam
// (x_w = 18 cm, float spacing 1.9e-6 cm).
TEST_P(Box2DFreeDisc, MatchesEquationFive) {
  const auto [e, dt, x0] = GetParam();
  const Model m = paper_model(dt, true, false);
  const FreeRun r = free_disc(e.species, dt, x0, m.Lx);
  const double tau = m.species[e.species].mass / m.species[e.species].drag;
  const FreeResponse exact = free_response(m.drive, tau);
  std::printf("[measured] free disc species %d dt %g x0 %g: v_amp %.5f cm/s, lag %.4f deg, x_amp %.6f cm "
              "(exact %.6f)\n", e.species, dt, x0, r.v.amplitude, r.v.lag * 180 / kPi, r.x.amplitude,
              exact.velocity_amplitude / m.drive.omega());
  RecordProperty("v_amp", std::to_string(r.v.amplitude));
  RecordProperty("lag_deg", std::to_string(r.v.lag * 180 / kPi));
  RecordProperty("x_amp", std::to_string(r.x.amplitude));
  EXPECT_NEAR(r.v.amplitude, e.v_amp, 0.005 * e.v_amp);
  EXPECT_NEAR(r.v.lag * 180 / kPi, e.lag_deg, 0.005 * e.lag_deg);
  EXPECT_NEAR(r.x.amplitude, e.x_amp, 0.01 * e.x_amp);  // x_amp of physics.md has 2-4 digits
  // Against the closed form itself, to the fit's precision.
  EXPECT_NEAR(r.v.amplitude, exact.velocity_amplitude, 1e-3 * exact.velocity_amplitude);
  EXPECT_NEAR(r.v.lag, exact.lag, 1e-3);
  EXPECT_NEAR(r.x.amplitude, exact.velocity_amplitude / m.drive.omega(),
              5e-3 * exact.velocity_amplitude / m.drive.omega());
}

INSTANTIATE_TEST_SUITE_P(SmallAndBig, Box2DFreeDisc,
                         ::testing::Combine(::testing::Values(FreeExpect{1, 13.45, 0.1784, 81.5},
                                                              FreeExpect{0, 0.336, 0.0045, 89.8}),
                                            ::testing::Values(1e-4, 1e-3), ::testing::Values(20.0, 38.0)));

// The 320 cm tray: a big disc at x = 300 cm (x_w = 140 cm, float spacing
// 1.5e-5 cm) moves 3.4e-5 cm per step at dt = 1e-4 s. Box2D's float sum
// alone loses part of that; the double-precision positions keep it.
TEST(Box2DFreeDiscLongTray, DoublePositionsKeepSlowDrifts) {
  const double dt = 1e-4, Lx = 320.0, x0 = 300.0;
  const Model m = paper_model(dt, true, false);
  const double x_exact = free_response(m.drive, m.species[0].mass / m.species[0].drag).velocity_amplitude /
                         m.drive.omega();
  const FreeRun r = free_disc(0, dt, x0, Lx);
  Box2DOptions off;
  off.double_positions = false;
  const FreeRun f = free_disc(0, dt, x0, Lx, off);
  std::printf("[measured] 320 cm tray, big disc at x = 300 cm, dt 1e-4 s: x_amp %.6f cm with double "
              "positions, %.6f cm with Box2D's floats alone (exact %.6f)\n",
              r.x.amplitude, f.x.amplitude, x_exact);
  EXPECT_NEAR(r.v.amplitude, 0.336, 0.005 * 0.336);
  EXPECT_NEAR(r.x.amplitude, x_exact, 5e-3 * x_exact);
  // Pins why the option exists: float positions alone are off by > 1%.
  EXPECT_GT(std::abs(f.x.amplitude / x_exact - 1), 0.01);
}

// Both backends draw the same noise, keyed by (seed, step, disc): two free
// discs with drive and noise follow the same velocities in both, to float
// precision (Box2D stores velocities as float: relative 6e-8 per step).
TEST(Box2DBath, SharesTheNoiseHistoryOfTheReference) {
  Model m = paper_model(1e-4, true, true);
  m.seed = 99;
  DiscState d;
  add_disc(d, 0, 1.0, 10.0, 10.0, 0.0, 0.0);
  add_disc(d, 1, 0.7, 30.0, 10.0, 0.0, 0.0);
  auto a = make_reference_backend(m, d, ReferenceOptions{});
  auto b = box2d(m, d);
  DiscState sa, sb;
  double worst = 0, scale = 0;
  for (int k = 0; k < 20; ++k) {
    a->advance(500);
    b->advance(500);
    a->read_state(sa);
    b->read_state(sb);
    for (std::size_t i = 0; i < 2; ++i) {
      worst = std::max({worst, std::abs(sa.vx[i] - sb.vx[i]), std::abs(sa.vy[i] - sb.vy[i])});
      scale = std::max({scale, std::abs(sa.vx[i]), std::abs(sa.vy[i])});
    }
  }
  std::printf("[measured] noise history: largest velocity difference %.3g cm/s of %.3g cm/s\n", worst, scale);
  EXPECT_GT(scale, 1.0);  // the discs did move
  EXPECT_LT(worst, 1e-5 * scale);
}

// ---------------------------------------------------------------------------
// Head-on collisions: e = 0.8 for every pair type and the wall.

struct Outcome {
  double e = 0;            // restitution from the velocities (1)
  double max_overlap = 0;  // deepest overlap seen / D of the smaller disc (1)
};

// Two discs (or a disc and the wall y = 0 when sb < 0) approaching head-on at
// relative speed v; drag, drive and noise off. The start gap puts the first
// overlap in the middle of a step.
Outcome collide(int sa, int sb, double v, double dt, const Box2DOptions& opt = {}) {
  Model m = frictionless(paper_model(dt, false, false));
  const double Da = sa == 0 ? 1.0 : 0.7, Db = sb == 0 ? 1.0 : 0.7;
  // At least 0.01 cm, and a whole number of steps plus one half: the first
  // overlap falls in the middle of a step, not on its end.
  const double vdt = v * dt, gap = (std::ceil(0.01 / vdt) + 0.5) * vdt;
  const DiscState d = head_on_pair(m, sa, sb, v, gap);
  auto b = box2d(m, d, opt);
  DiscState s;
  Outcome o;
  // Until the pair separates (the discs would meet again across the seam
  // after about Lx / (e v), far later).
  const std::uint64_t limit = std::uint64_t(4.0 * gap / vdt) + 100;
  for (std::uint64_t k = 0; k < limit; ++k) {
    b->advance(1);
    b->read_state(s);
    const double overlap = sb < 0 ? Da / 2 - s.y[0] : (Da + Db) / 2 - std::abs(s.x[1] - s.x[0]);
    const double separating = sb < 0 ? s.vy[0] : s.vx[1] - s.vx[0];
    o.max_overlap = std::max(o.max_overlap, overlap / std::min(Da, sb < 0 ? Da : Db));
    if (separating > 0 && overlap < 0) break;
  }
  b->advance(5);
  b->read_state(s);
  o.e = sb < 0 ? s.vy[0] / v : (s.vx[1] - s.vx[0]) / v;
  return o;
}

struct Pair {
  int a, b;  // species, b = -1 for the wall
};

class Box2DHeadOn : public ::testing::TestWithParam<std::tuple<Pair, double, double>> {};

TEST_P(Box2DHeadOn, RestitutionIsEightTenths) {
  const auto [p, v, dt] = GetParam();
  const Outcome o = collide(p.a, p.b, v, dt);
  std::printf("[measured] head-on %d-%d v %g cm/s dt %g s: e = %.6f, max overlap %.4f D\n", p.a, p.b, v,
              dt, o.e, o.max_overlap);
  EXPECT_NEAR(o.e, 0.800, 0.005) << "v = " << v << " dt = " << dt;
}

INSTANTIATE_TEST_SUITE_P(PairsAndWall, Box2DHeadOn,
                         ::testing::Combine(::testing::Values(Pair{0, 0}, Pair{0, 1}, Pair{1, 1},
                                                              Pair{0, -1}, Pair{1, -1}),
                                            ::testing::Values(0.1, 1.0, 10.0, 100.0, 200.0),
                                            ::testing::Values(1e-4, 1e-3)));

// Sub-steps, warm starting and continuous collision leave isolated
// collisions alone. (The overlap here is sampled at model-step ends: with 4
// sub-steps the contact is found and resolved within one model step.)
TEST(Box2DHeadOnOptions, OptionsKeepRestitution) {
  Box2DOptions sub4;
  sub4.substeps = 4;
  Box2DOptions warm;
  warm.warm_starting = true;
  Box2DOptions ccd;
  ccd.continuous = true;
  const Outcome plain = collide(0, 1, 200.0, 1e-3);
  const Outcome a = collide(0, 1, 200.0, 1e-3, sub4), b = collide(1, -1, 200.0, 1e-3, sub4);
  const Outcome c = collide(0, 1, 200.0, 1e-3, warm), w = collide(1, -1, 200.0, 1e-3, ccd);
  std::printf("[measured] 200 cm/s, dt 1e-3: 4 substeps e = %.6f (big-small), %.6f (small-wall), step-end "
              "overlap %.4f D vs %.4f D with 1; warm starting e = %.6f; continuous e = %.6f (small-wall)\n",
              a.e, b.e, a.max_overlap, plain.max_overlap, c.e, w.e);
  EXPECT_NEAR(a.e, 0.8, 0.005);
  EXPECT_NEAR(b.e, 0.8, 0.005);
  EXPECT_NEAR(c.e, 0.8, 0.005);
  EXPECT_NEAR(w.e, 0.8, 0.005);
  EXPECT_LT(a.max_overlap, 0.5 * plain.max_overlap);
}

// ---------------------------------------------------------------------------
// Noise only: M <v_a^2> = Gamma / mu per component and species.
//
// As in test_noise.cpp the discs are tiny (D = 0.01 cm, 4 cm apart on a
// 200 x 200 cm tray) so that they practically never meet. They start at
// rest; after 3 tau the temperature is within e^{-6} = 0.25% of its final
// value. The exact OU step makes kT independent of dt, so the slow big
// species is run at a coarse dt, the small one also at dt = 1e-3 s; Box2D
// carries every velocity in both.
//
// Error bar: the samples of v^2 of one disc form an AR(1) sequence with
// correlation rho = exp(-2 s / tau) at spacing s, so n samples count as
// n (1 - rho) / (1 + rho) independent ones; Var(M v^2) = 2 (kT)^2.
struct NoiseCase {
  double dt;        // (s)
  int big, small;   // discs per species
  double samples_tau_b;  // sampling window after equilibration, in tau_b (or tau_s when big = 0)
};

class Box2DNoise : public ::testing::TestWithParam<NoiseCase> {};

TEST_P(Box2DNoise, TemperaturePerSpecies) {
  const NoiseCase c = GetParam();
  Model m = paper_model(c.dt, false, true);
  m.Lx = m.Ly = 200.0;
  m.seed = 4321;
  DiscState d;
  // Rows 3 cm apart from y = 26.5 cm: over the run a disc diffuses about
  // 10 cm (D = kT/mu = 1.7 cm^2/s), so the walls, which this test is not
  // about, stay out of reach.
  for (int k = 0; k < c.big + c.small; ++k)
    add_disc(d, k < c.big ? 0 : 1, 0.01, 2.0 + 4.0 * (k % 50), 26.5 + 3.0 * (k / 50), 0.0, 0.0);
  auto b = box2d(m, d);
  const double tau[2] = {m.species[0].mass / m.species[0].drag, m.species[1].mass / m.species[1].drag};
  const double tau_slow = c.big > 0 ? tau[0] : tau[1];
  b->advance(std::uint64_t(std::ceil(3 * tau_slow / m.dt)));
  // Samples every 3 tau_s (0.26 s): independent for the small discs,
  // correlated for the big ones (accounted for below).
  const std::uint64_t chunk = std::uint64_t(std::ceil(3 * tau[1] / m.dt));
  const double spacing = double(chunk) * m.dt;
  const int samples = int(std::ceil(c.samples_tau_b * tau_slow / spacing));
  EnergyMoments mo;
  DiscState s;
  for (int k = 0; k < samples; ++k) {
    b->advance(chunk);
    b->read_state(s);
    mo.add(s, m);
  }
  const double* count = mo.count;
  for (int sp = 0; sp < 2; ++sp) {
    if (count[sp] == 0) continue;
    const double mean = mo.mean(sp);
    const double var = mo.variance(sp);
    const double rho = std::exp(-2 * spacing / tau[sp]);
    const double independent = count[sp] * (1 - rho) / (1 + rho);
    const double err = std::sqrt(var / independent);
    const double expect = m.Gamma / m.species[sp].drag;  // 0.714 (big), 0.588 (small) erg
    std::printf("[measured] dt %g: kT species %d = %.4f +- %.4f erg (expect %.4f, %+.2f%%)\n", m.dt, sp, mean,
                err, expect, 100 * (mean / expect - 1));
    RecordProperty(sp == 0 ? "kT_big" : "kT_small", std::to_string(mean) + " +- " + std::to_string(err));
    EXPECT_LT(err, 0.01 * expect) << "the sample is too small for a 3% test";
    EXPECT_NEAR(mean, expect, 0.03 * expect) << "species " << sp;
  }
  EXPECT_EQ(box2d_stats(*b).outside, 0u);
}

INSTANTIATE_TEST_SUITE_P(BothSpecies, Box2DNoise,
                         ::testing::Values(NoiseCase{1e-2, 2000, 500, 6.0}, NoiseCase{1e-3, 0, 1000, 40.0}));

// ---------------------------------------------------------------------------
// The periodic seam.

// A big disc (left, moving +) and a small one (right, moving -) approach
// head-on at 20 cm/s while their centre of mass drifts at +100 cm/s. At the
// start the middle of their gap is at x0 (cm, taken modulo Lx); they touch
// about 10 ms later, when the centre of mass has moved 1 cm. Returns the
// state after 50 ms (dt = 1 ms), when the pair has moved 5 cm.
DiscState seam_collision(double x0, Box2DStats* stats = nullptr) {
  Model m = frictionless(paper_model(1e-3, false, false));
  const double v = 20.0, drift = 100.0;  // relative speed, centre-of-mass speed (cm/s)
  const double Mb = m.species[0].mass, Ms = m.species[1].mass;
  const double gap = v * 10.5e-3;  // first overlap in the middle of the 11th step
  auto wrap = [&](double x) { return std::fmod(std::fmod(x, m.Lx) + m.Lx, m.Lx); };
  DiscState d;
  add_disc(d, 0, 1.0, wrap(x0 - 0.5 - gap / 2), 10.0, drift + v * Ms / (Mb + Ms), 0.0);
  add_disc(d, 1, 0.7, wrap(x0 + 0.35 + gap / 2), 10.0, drift - v * Mb / (Mb + Ms), 0.0);
  auto b = box2d(m, d);
  b->advance(50);
  DiscState s;
  b->read_state(s);
  if (stats) *stats = box2d_stats(*b);
  return s;
}

// The same collision at start points x0 from 3 cm before to 3 cm past the
// seam: the contact happens before, on and after the seam, with one disc
// or both wrapping before, during or after it, and with ghosts made and
// removed on the way. Each must equal the collision in the bulk.
TEST(Box2DSeam, CollisionAcrossTheSeamEqualsTheBulk) {
  const double Lx = 40.0;
  const DiscState bulk = seam_collision(Lx / 2 - 2.0);
  // The collision did happen (small disc: 100 - 19.4 before, about 100 + 15.5 after).
  ASSERT_GT(bulk.vx[1], 110.0);
  int cases = 0, wrapped = 0;
  double worst_v = 0, worst_x = 0;
  for (double x0 = -3.0; x0 <= 3.0; x0 += 0.125) {
    Box2DStats st;
    const DiscState s = seam_collision(x0, &st);
    ++cases;
    if (st.wraps > 0) ++wrapped;
    for (std::size_t i = 0; i < 2; ++i) {
      worst_v = std::max({worst_v, std::abs(s.vx[i] - bulk.vx[i]), std::abs(s.vy[i] - bulk.vy[i])});
      const double rel = minimum_image_wrapped((s.x[i] - x0) - (bulk.x[i] - (Lx / 2 - 2.0)), Lx);
      worst_x = std::max(worst_x, std::abs(rel));
    }
  }
  std::printf("[measured] seam vs bulk, %d cases (%d with wraps): largest velocity difference %.3g cm/s "
              "(of 116 cm/s), position %.3g cm\n", cases, wrapped, worst_v, worst_x);
  EXPECT_GE(wrapped, cases / 2);  // most cases did wrap a disc
  // Velocities: equal up to float rounding (4 ulp of 116 cm/s = 5.5e-5 cm/s).
  // They are not bit-identical to the bulk: Box2D's contact normal is
  // d * (1/|d|) in float, which differs from unity by an ulp depending on
  // the float positions, and positions near |x_w| = 20 cm are coarser than
  // near the tray centre.
  EXPECT_LT(worst_v, 4 * 116.0 * 1.2e-7);
  // Positions: float spacing 1.9e-6 cm at |x_w| ~ 20 cm; Box2D's position
  // correction of the overlap acts on these floats.
  EXPECT_LT(worst_x, 1e-4);
}

// Every physical pair is represented once: a ring of 41 big discs around
// the 40 cm tray (spacing 40/41 cm, overlap 0.024 cm each) has 41 touching
// contacts, one of them through the seam, and stays at rest.
TEST(Box2DSeam, EveryPairOnceRingAroundTheTray) {
  Model m = frictionless(paper_model(1e-3, false, false));
  DiscState d;
  const int n = 41;
  for (int k = 0; k < n; ++k) add_disc(d, 0, 1.0, (k + 0.5) * m.Lx / n, 10.0, 0.0, 0.0);
  auto b = box2d(m, d);
  b->advance(100);
  const Box2DStats st = box2d_stats(*b);
  DiscState s;
  b->read_state(s);
  double vmax = 0;
  for (std::size_t i = 0; i < s.size(); ++i) vmax = std::max({vmax, std::abs(s.vx[i]), std::abs(s.vy[i])});
  std::printf("[measured] ring of %d: %llu contacts, %llu through the seam, largest speed %.3g cm/s\n", n,
              static_cast<unsigned long long>(st.contacts), static_cast<unsigned long long>(st.seam_contacts), vmax);
  EXPECT_EQ(st.contacts, std::uint64_t(n));
  EXPECT_EQ(st.seam_contacts, 1u);
  EXPECT_LT(vmax, 1e-3);  // balanced: position correction pushes every disc equally from both sides
}

// Frictionless periodic gas, drive, drag and noise off, e = 0.8: total
// x-momentum is conserved (walls are frictionless, normals exactly +-y), also
// with discs crossing the seam all the time.
TEST(Box2DSeam, MomentumConservedAcrossTheSeam) {
  const Scenario sc = parse_scenario(
      "[species.big]\narea_fraction = 0.15\n[species.small]\narea_fraction = 0.15\n[run]\nseed = 3\n",
      "momentum.toml", {});
  const DiscState init = build_initial_state(sc);
  Model m = frictionless(sc.model());
  m.dt = 1e-3;
  m.Gamma = 0;
  m.drive = TrayDrive{0.0, 0.0};
  DiscState d = init;
  std::mt19937_64 gen(17);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double s = d.species[i] == 0 ? 5.0 : 25.0;  // cm/s, about equal energies
    d.vx[i] = 15.0 + s * g(gen);  // a drift: discs keep crossing the seam
    d.vy[i] = s * g(gen);
  }
  auto b = box2d(m, d);
  DiscState s;
  b->read_state(s);
  auto energy = [&](const DiscState& st) {
    double e = 0;
    for (std::size_t i = 0; i < st.size(); ++i)
      e += 0.5 * m.species[st.species[i]].mass * (st.vx[i] * st.vx[i] + st.vy[i] * st.vy[i]);
    return e;
  };
  double p_scale = 0;
  for (std::size_t i = 0; i < s.size(); ++i) p_scale += m.species[s.species[i]].mass * std::abs(s.vx[i]);
  const double p0 = total_px(s, m), e0 = energy(s);
  double worst = 0;
  for (int k = 0; k < 10; ++k) {
    b->advance(500);
    b->read_state(s);
    worst = std::max(worst, std::abs(total_px(s, m) - p0));
  }
  const Box2DStats st = box2d_stats(*b);
  const double e1 = energy(s);
  std::printf("[measured] momentum: N = %zu, p0 = %.4f g cm/s, largest drift %.3g (%.3g of sum M|vx|), "
              "energy %.1f -> %.1f erg, %llu wraps\n",
              s.size(), p0, worst, worst / p_scale, e0, e1, static_cast<unsigned long long>(st.wraps));
  EXPECT_GT(st.wraps, 100u);   // the seam was crossed many times
  EXPECT_LT(e1, 0.7 * e0);     // many inelastic collisions happened
  // float velocities: each impulse is applied as v -= P / M in float, an
  // error of ~6e-8 of the momentum exchanged, random in sign; thousands of
  // collisions stay far below 1e-6 of the total.
  EXPECT_LT(worst, 1e-6 * p_scale);
}

// ---------------------------------------------------------------------------
// Nothing leaves the tray: the stripes scene (Phi_s, Phi_b) = (0.34, 0.30),
// 993 discs, with drive and noise. Also measures the speed.

struct SceneRun {
  double wall_seconds = 0;
  double cpu_seconds = 0;  // process CPU time: less sensitive to other load on the machine
  Box2DStats stats;
  double max_overlap = 0;
  double worst_out = 0;  // deepest reach past a wall / D (1)
  bool finite = true;
  std::size_t n = 0;
};

SceneRun run_stripes_scene(double dt, double duration, const Box2DOptions& o, double phi_s = 0.34,
                           double phi_b = 0.30) {
  const Scenario sc = parse_scenario("[species.big]\narea_fraction = " + std::to_string(phi_b) +
                                         "\n[species.small]\narea_fraction = " + std::to_string(phi_s) + "\n",
                                     "stripes.toml", {});
  const DiscState init = build_initial_state(sc);
  Model m = sc.model();
  m.dt = dt;
  auto b = box2d(m, init, o);
  SceneRun r;
  r.n = init.size();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const std::uint64_t steps = std::uint64_t(std::llround(duration / dt));
  DiscState s;
  for (int k = 0; k < 10; ++k) {
    b->advance(steps / 10);
    b->read_state(s);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) r.finite = false;
      const double rad = s.diameter[i] / 2;
      r.worst_out = std::max({r.worst_out, (rad - s.y[i]) / s.diameter[i], (s.y[i] + rad - m.Ly) / s.diameter[i]});
      if (!(s.x[i] >= 0 && s.x[i] < m.Lx)) r.finite = false;
    }
    r.max_overlap = std::max(r.max_overlap, b->take_diagnostics().max_overlap);
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
  r.stats = box2d_stats(*b);
  return r;
}

class Box2DContainment : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(Box2DContainment, StripesSceneStaysOnTheTray) {
  const auto [dt, duration] = GetParam();
  const SceneRun r = run_stripes_scene(dt, duration, Box2DOptions{});
  const double body_steps = double(r.n) * double(r.stats.steps);
  const double own_share = r.stats.own_seconds / (r.stats.own_seconds + r.stats.step_seconds);
  std::printf("[measured] stripes scene N = %zu dt %g s, %g s: %.3g body-steps/s wall (%.3f us), %.3f us CPU "
              "per body-step, own work %.1f%% of backend time (b2World::Step %.3f s, own %.3f s); max overlap "
              "%.4f, deepest wall reach %.4f D, %llu wraps, %llu clamped\n",
              r.n, dt, duration, body_steps / r.wall_seconds, 1e6 * r.wall_seconds / body_steps,
              1e6 * r.cpu_seconds / body_steps, 100 * own_share, r.stats.step_seconds, r.stats.own_seconds,
              r.max_overlap, r.worst_out, static_cast<unsigned long long>(r.stats.wraps),
              static_cast<unsigned long long>(r.stats.clamped));
  RecordProperty("body_steps_per_second", std::to_string(body_steps / r.wall_seconds));
  RecordProperty("own_share", std::to_string(own_share));
  EXPECT_EQ(r.n, 993u);
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.stats.outside, 0u);
  EXPECT_EQ(r.stats.clamped, 0u);
  EXPECT_GT(r.stats.wraps, 0u);
  // Box2D finds a contact one step late, so a fresh overlap (with a disc or
  // a wall) reaches v_n dt before the solver acts, plus the resting slop
  // b2_linearSlop = 0.005 cm. Bound: approach at up to the tray speed
  // A w_d = 90.5 cm/s, relative to a mean small disc (0.7 cm): 0.136 at
  // dt = 1e-3 s, 0.020 at 1e-4 s. Nothing like a disc passing a wall.
  const double bound = (0.005 + 1.2 * 2 * kPi * 12.0 * dt) / 0.7;
  EXPECT_LT(r.worst_out, bound);
  EXPECT_LT(r.max_overlap, bound);
}

INSTANTIATE_TEST_SUITE_P(TwoSteps, Box2DContainment,
                         ::testing::Values(std::make_tuple(1e-3, 2.0), std::make_tuple(1e-4, 0.5)));

// ---------------------------------------------------------------------------
// Where Box2D and the spring-dashpot reference must disagree.
//
// Three equal big discs touch in a line at rest; a fourth hits the end at v.
// In the reference (and in nature, for stiff discs) the pulse runs through
// the chain as a sequence of nearly separate binary collisions and the far
// disc leaves fastest. Box2D solves all contacts of a step together, as
// velocity constraints; only the contact that approaches gets restitution
// (velocityBias = -e v_n), the touching ones (v_n = 0) act as inelastic
// constraints. The touching discs therefore respond as one rigid body of
// mass 3M: v_striker = (1 - 3e)/4 v = -0.35 v, the cluster (1 + e)/4 v =
// 0.45 v together (momentum conserved, energy lost as in an e = 0.8
// collision of M with 3M). Scenes where discs are pressed together (dense
// stripes, the walls) inherit this: an impulse spreads over the whole
// cluster instead of travelling as a wave.
std::vector<double> chain_hit(bool use_box2d, double v, const Box2DOptions& o = {}) {
  Model m = frictionless(paper_model(use_box2d ? 1e-4 : 6e-6, false, false));
  DiscState d;
  add_disc(d, 0, 1.0, 18.0 - 0.02, 10.0, v, 0.0);  // the striker, 0.02 cm gap
  add_disc(d, 0, 1.0, 19.0, 10.0, 0.0, 0.0);
  add_disc(d, 0, 1.0, 20.0, 10.0, 0.0, 0.0);
  add_disc(d, 0, 1.0, 21.0, 10.0, 0.0, 0.0);
  auto b = use_box2d ? box2d(m, d, o) : make_reference_backend(m, d, ReferenceOptions{});
  b->advance(std::uint64_t(std::llround(0.05 / m.dt)));  // 50 ms: ten contact times of the reference
  DiscState s;
  b->read_state(s);
  std::vector<double> out;
  for (std::size_t i = 0; i < s.size(); ++i) out.push_back(s.vx[i] / v);
  return out;
}

TEST(Box2DKnownDifference, ChainHitRespondsAsRigidCluster) {
  const double v = 10.0, e = 0.8;
  const std::vector<double> ref = chain_hit(false, v), b2d = chain_hit(true, v);
  std::printf("[measured] chain hit / v: reference (%.4f, %.4f, %.4f, %.4f), box2d (%.4f, %.4f, %.4f, %.4f)\n",
              ref[0], ref[1], ref[2], ref[3], b2d[0], b2d[1], b2d[2], b2d[3]);
  double p_ref = 0, p_b2d = 0;
  for (int i = 0; i < 4; ++i) { p_ref += ref[i]; p_b2d += b2d[i]; }
  EXPECT_NEAR(p_ref, 1.0, 1e-6);  // both conserve momentum (equal masses)
  EXPECT_NEAR(p_b2d, 1.0, 1e-5);
  // Box2D: the rigid-cluster answer.
  EXPECT_NEAR(b2d[0], (1 - 3 * e) / 4, 0.01);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(b2d[i], (1 + e) / 4, 0.01) << "disc " << i;
  // Reference: the far disc leaves first and fastest, the striker nearly stops.
  EXPECT_GT(ref[3], 0.6);
  EXPECT_GT(ref[3], ref[2]);
  EXPECT_GT(std::abs(ref[0]), 0.0);
  EXPECT_LT(std::abs(ref[0]), 0.2);
  // The pinned difference: the far disc, 0.45 v in Box2D against > 0.6 v.
  EXPECT_GT(ref[3] - b2d[3], 0.15);
}

// ---------------------------------------------------------------------------
// Interface details.

TEST(Box2DBackendApi, FixedDiscsWallForcesAndState) {
  Model m = paper_model(1e-4, false, false);
  m = frictionless(m);
  DiscState d;
  add_disc(d, 0, 1.0, 39.8, 10.0, 0.0, 0.0);   // will be fixed; straddles the seam
  add_disc(d, 1, 0.7, 1.5, 10.0, -30.0, 0.0);  // hits it across the seam
  add_disc(d, 0, 1.0, 10.0, 0.6, 0.0, -10.0);  // hits the bottom wall
  auto b = box2d(m, d);
  b->set_fixed(0, true);
  b->advance(2000);  // 0.2 s
  const Diagnostics g = b->take_diagnostics();
  DiscState s;
  b->read_state(s);
  EXPECT_NEAR(g.elapsed, 0.2, 1e-12);
  // Fixed disc: stayed, felt the small disc's impulse M (1 + e) v along -x.
  EXPECT_NEAR(s.x[0], 39.8, 1e-12);
  EXPECT_EQ(s.vx[0], 0.0);
  ASSERT_EQ(g.fixed_index.size(), 1u);
  EXPECT_EQ(g.fixed_index[0], 0u);
  const double J = 0.03 * 1.8 * 30.0;  // dyn s
  EXPECT_NEAR(g.fixed_force_x[0] * g.elapsed, -J, 1e-4 * J);
  EXPECT_NEAR(g.fixed_force_y[0] * g.elapsed, 0.0, 1e-6);
  EXPECT_NEAR(s.vx[1], 0.8 * 30.0, 1e-4);  // bounced back off the fixed (infinite-mass) disc
  // Bottom wall: impulse M (1 + e) v; nothing on the top wall.
  EXPECT_NEAR(g.wall_force_bottom * g.elapsed, 1.0 * 1.8 * 10.0, 1e-4 * 18.0);
  EXPECT_EQ(g.wall_force_top, 0.0);
  EXPECT_NEAR(s.vy[2], 8.0, 1e-4);
  EXPECT_LT(g.max_overlap, 0.01);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_TRUE(s.x[i] >= 0 && s.x[i] < m.Lx);
  EXPECT_EQ(b->step_count(), 2000u);
  EXPECT_EQ(b->name(), "box2d");
  // Released again: no longer reported as fixed.
  b->set_fixed(0, false);
  const Diagnostics g2 = b->take_diagnostics();
  EXPECT_TRUE(g2.fixed_index.empty());
  EXPECT_THROW(box2d_stats(*make_reference_backend(m, d, ReferenceOptions{})), std::invalid_argument);
}

}  // namespace
}  // namespace trayseg::test

namespace trayseg::test {
namespace {

// Box2DOptions::bare_steps (for `trayseg bench --box2d-glue`): the Steps
// alone. A disc moving across the seam keeps its velocity exactly (no drag,
// no noise) and is not wrapped; the full step changes it and wraps it.
TEST(Box2DBackendApi, BareStepsAreTheStepsAlone) {
  const Model m = paper_model(1e-3, true, true);
  DiscState d;
  add_disc(d, 0, 1.0, m.Lx - 0.5, 10.0, 50.0, 0.0);
  Box2DOptions bare;
  bare.bare_steps = true;
  EXPECT_FALSE(Box2DOptions{}.bare_steps);  // off by default
  auto a = box2d(m, d, bare), b = box2d(m, d);
  a->advance(60);  // 3 cm at 50 cm/s: past the seam and its 1 cm hysteresis
  b->advance(60);
  DiscState sa, sb;
  a->read_state(sa);
  b->read_state(sb);
  EXPECT_EQ(a->step_count(), 60u);
  EXPECT_EQ(sa.vx[0], 50.0);
  EXPECT_EQ(sa.vy[0], 0.0);
  EXPECT_NEAR(sa.x[0], 2.5, 1e-3);  // moved h v per Step, reported wrapped into [0, Lx)
  EXPECT_EQ(box2d_stats(*a).wraps, 0u);
  EXPECT_EQ(box2d_stats(*a).world_steps, 60u);
  EXPECT_NE(sb.vx[0], 50.0);  // the full step: drag toward the tray's velocity, and noise
  EXPECT_EQ(box2d_stats(*b).wraps, 1u);
}

}  // namespace
}  // namespace trayseg::test
