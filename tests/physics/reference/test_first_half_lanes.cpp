// The SIMD first half of the reference step (first_half_lanes.hpp) gives
// the scalar loop's bits on every instruction set this machine has, and a
// whole run gives the bits committed below on every one of them: what the
// README promises for machines of different SIMD widths.
#include "physics/reference/first_half_lanes.hpp"

#include "app/driver/backend_factory.hpp"
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/analysis/observables.hpp"
#include "physics/model/tray_bath.hpp"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstring>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace trayseg::test {
namespace {

// Each target this machine runs and Highway compiled, made the dispatch's
// choice in turn; the machine's own choice again at the end.
template <class F>
void for_each_target(F&& f) {
  const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (const std::int64_t t : targets) {
    hwy::SetSupportedTargetsForTest(t);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
    SCOPED_TRACE(hwy::TargetName(t));
    ASSERT_EQ(simd_target(), hwy::TargetName(t));
    f();
  }
  hwy::SetSupportedTargetsForTest(0);
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

struct Discs {
  std::vector<double> x, y, vx, vy, fx, fy, x0, y0;
  std::vector<std::uint8_t> species, fixed;
  std::vector<std::uint32_t> id;
};

Discs random_discs(std::size_t n, std::uint32_t seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Discs d;
  for (std::size_t i = 0; i < n; ++i) {
    d.x.push_back(40 * u(g)); d.y.push_back(20 * u(g));
    d.vx.push_back(30 * u(g)); d.vy.push_back(30 * u(g));
    d.fx.push_back(1e4 * u(g)); d.fy.push_back(1e4 * u(g));
    d.x0.push_back(d.x.back() + 0.1 * u(g)); d.y0.push_back(d.y.back() + 0.1 * u(g));
    d.species.push_back(g() % 2); d.fixed.push_back(g() % 7 == 0);
    d.id.push_back(std::uint32_t(g()));  // any disc number: all 32 bits of the Philox index
  }
  return d;
}

// The scalar loop of ReferenceBackend::first_half, written against the
// model's TrayBath::apply.
double scalar_first_half(const Discs& in, Discs& out, const TrayBath& bath, const double inv_mass[2],
                         double hdt, bool pending, std::uint64_t step) {
  const TrayBath::StepCoefficients k = bath.coefficients(step);
  double dmax = 0;
  for (std::size_t i = 0; i < in.x.size(); ++i) {
    if (in.fixed[i]) {
      out.x[i] = in.x[i]; out.y[i] = in.y[i]; out.vx[i] = 0; out.vy[i] = 0;
      continue;
    }
    const int sp = in.species[i];
    const double ax = in.fx[i] * inv_mass[sp], ay = in.fy[i] * inv_mass[sp];
    double vx = in.vx[i], vy = in.vy[i];
    if (pending) { vx += hdt * ax; vy += hdt * ay; }
    vx += hdt * ax;
    vy += hdt * ay;
    double x = in.x[i] + hdt * vx, y = in.y[i] + hdt * vy;
    bath.apply(k, sp, in.id[i], step, vx, vy);
    x += hdt * vx;
    y += hdt * vy;
    out.x[i] = x; out.y[i] = y; out.vx[i] = vx; out.vy[i] = vy;
    const double ddx = x - in.x0[i], ddy = y - in.y0[i];
    dmax = std::max(dmax, ddx * ddx + ddy * ddy);
  }
  return dmax;
}

double lanes_first_half(const Discs& in, Discs& out, const TrayBath& bath, const double inv_mass[2],
                        double hdt, bool pending, std::uint64_t step, std::size_t lo, std::size_t hi) {
  const TrayBath::StepCoefficients k = bath.coefficients(step);
  FirstHalfLanes a;
  a.lo = lo; a.hi = hi;
  a.x = in.x.data(); a.y = in.y.data(); a.vx = in.vx.data(); a.vy = in.vy.data();
  a.x_out = out.x.data(); a.y_out = out.y.data(); a.vx_out = out.vx.data(); a.vy_out = out.vy.data();
  a.fx = in.fx.data(); a.fy = in.fy.data(); a.x0 = in.x0.data(); a.y0 = in.y0.data();
  a.species = in.species.data(); a.fixed = in.fixed.data(); a.id = in.id.data();
  a.hdt = hdt;
  a.pending = pending;
  for (int s = 0; s < 2; ++s) a.inv_mass[s] = inv_mass[s];
  set_bath_step(a, bath, k, step);
  return first_half_lanes(a);
}

TrayBath test_bath(double Gamma, std::uint64_t seed) {
  const TrayDrive drive{1.2, 12.0};
  const std::array<TrayBath::SpeciesParams, 2> sp = {{{0.15, 2.0}, {0.6, 4.0}}};
  return TrayBath(drive, sp, Gamma, 6e-6, seed, NoiseDistribution::Uniform);
}

TEST(FirstHalfLanes, ScalarBitsOnEveryInstructionSet) {
  const double inv_mass[2] = {1 / 0.15, 1 / 0.6};
  // 37 discs: whole vectors and a partial one on every width (2, 4, 8 lanes).
  const Discs in = random_discs(37, 11);
  int cases = 0;
  for_each_target([&] {
    for (const double Gamma : {0.0, 50.0}) {
      for (const std::uint64_t seed : {std::uint64_t(1), std::uint64_t(0x9e3779b97f4a7c15ull)}) {
        const TrayBath bath = test_bath(Gamma, seed);
        for (const bool pending : {false, true}) {
          // A step whose counter has both words set.
          for (const std::uint64_t step : {std::uint64_t(0), std::uint64_t(123456789012ull)}) {
            Discs want = in, got = in;
            const double dwant = scalar_first_half(in, want, bath, inv_mass, 3e-6, pending, step);
            // Two ranges that do not start on a vector boundary, as threads own them.
            const double d1 = lanes_first_half(in, got, bath, inv_mass, 3e-6, pending, step, 0, 13);
            const double d2 = lanes_first_half(in, got, bath, inv_mass, 3e-6, pending, step, 13, 37);
            EXPECT_EQ(std::max(d1, d2), dwant);
            for (std::size_t i = 0; i < in.x.size(); ++i) {
              ASSERT_EQ(bits(got.x[i]), bits(want.x[i])) << i;
              ASSERT_EQ(bits(got.y[i]), bits(want.y[i])) << i;
              ASSERT_EQ(bits(got.vx[i]), bits(want.vx[i])) << i;
              ASSERT_EQ(bits(got.vy[i]), bits(want.vy[i])) << i;
            }
            ++cases;
          }
        }
      }
    }
    // The noise did something: with it the velocities differ from without.
    Discs quiet = in, noisy = in;
    lanes_first_half(in, quiet, test_bath(0, 1), inv_mass, 3e-6, false, 5, 0, 37);
    lanes_first_half(in, noisy, test_bath(50, 1), inv_mass, 3e-6, false, 5, 0, 37);
    EXPECT_NE(quiet.vx, noisy.vx);
  });
  EXPECT_GT(cases, 0);
}

// A range shorter than one vector, and an empty one.
TEST(FirstHalfLanes, RangesShorterThanAVector) {
  const double inv_mass[2] = {1 / 0.15, 1 / 0.6};
  Discs in = random_discs(3, 5);
  in.fixed = {0, 0, 0};  // no held disc: each one moves
  const TrayBath bath = test_bath(50, 7);
  for_each_target([&] {
    Discs want = in, got = in;
    const double dwant = scalar_first_half(in, want, bath, inv_mass, 3e-6, true, 9);
    EXPECT_EQ(lanes_first_half(in, got, bath, inv_mass, 3e-6, true, 9, 0, 3), dwant);
    EXPECT_EQ(got.vx, want.vx);
    EXPECT_EQ(got.y, want.y);
    EXPECT_EQ(lanes_first_half(in, got, bath, inv_mass, 3e-6, true, 9, 2, 2), 0.0);
  });
}

// The stripes scene, 8333 steps (0.05 s) from its packing on one thread:
// the final state's hash on every instruction set is the one committed here,
// measured on this project's build machine (AVX-512) with Debian 12's
// compiler and libm. A change of it is a change of the physics' bits.
TEST(FirstHalfLanes, StripesRunGivesTheCommittedBitsOnEveryInstructionSet) {
  constexpr std::uint64_t kCommitted = 0x6ed7d96d60b5d799ull;
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  for_each_target([&] {
    auto b = make_backend(s, init, 1);
    b->advance(8333);
    DiscState end;
    b->read_state(end);
    EXPECT_EQ(state_hash(end), kCommitted) << std::hex << state_hash(end);
  });
}

}  // namespace
}  // namespace trayseg::test
