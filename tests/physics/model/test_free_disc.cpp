// A free disc on the tray (eq. 5): velocity and displacement amplitude and
// the lag behind the tray velocity, against physics.md, at several dt.
#include "physics/reference/reference_backend.hpp"
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace trayseg::test {
namespace {

struct Expect {
  int species;
  double v_amp, x_amp, lag_deg;  // physics.md
};

class FreeDisc : public ::testing::TestWithParam<std::tuple<Expect, double>> {};

TEST_P(FreeDisc, MatchesEquationFive) {
  const auto [e, dt] = GetParam();
  const Model m = paper_model(dt, true, false);
  DiscState d;
  add_disc(d, e.species, e.species == 0 ? 1.0 : 0.7, 20.0, 10.0, 0.0, 0.0);
  auto b = make_reference_backend(m, d, ReferenceOptions{});
  // Let the start-up transient decay: 8 relaxation times (e^-8 = 3e-4).
  const double tau = m.species[e.species].mass / m.species[e.species].drag;
  b->advance(std::uint64_t(std::ceil(8 * tau / dt)));
  const double w = m.drive.omega(), period = 1.0 / m.drive.frequency;
  const std::uint64_t per_sample = std::max<std::uint64_t>(1, std::uint64_t(period / 200 / dt));
  std::vector<double> t, vx, x;
  DiscState s;
  double x_prev = 0, unwrap = 0;
  for (int k = 0; k < 800; ++k) {  // about four periods
    b->advance(per_sample);
    b->read_state(s);
    if (k > 0 && s.x[0] - x_prev > 20) unwrap -= 40;
    if (k > 0 && s.x[0] - x_prev < -20) unwrap += 40;
    x_prev = s.x[0];
    t.push_back(b->time());
    vx.push_back(s.vx[0]);
    x.push_back(s.x[0] + unwrap);
  }
  const Fit fv = fit_sinusoid(t, vx, w);
  const Fit fx = fit_sinusoid(t, x, w);
  std::printf("measured: species %d dt %g s: velocity amplitude %.5f cm/s, lag %.4f deg, "
              "displacement amplitude %.6f cm\n",
              e.species, dt, fv.amplitude, fv.lag * 180 / kPi, fx.amplitude);
  EXPECT_NEAR(fv.amplitude, e.v_amp, 0.005 * e.v_amp);
  EXPECT_NEAR(fv.lag * 180 / kPi, e.lag_deg, 0.005 * e.lag_deg);
  EXPECT_NEAR(fx.amplitude, e.x_amp, 0.01 * e.x_amp);  // x_amp of physics.md has 3-4 digits
  // Against the closed form itself, to the fit's precision.
  const FreeResponse exact = free_response(m.drive, tau);
  EXPECT_NEAR(fv.amplitude, exact.velocity_amplitude, 1e-3 * exact.velocity_amplitude);
  EXPECT_NEAR(fv.lag, exact.lag, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(SmallAndBig, FreeDisc,
                         ::testing::Combine(::testing::Values(Expect{1, 13.45, 0.1784, 81.5},
                                                              Expect{0, 0.336, 0.0045, 89.8}),
                                            ::testing::Values(6e-6, 1e-4, 4e-4)),
                         [](const auto& info) {
                           const Expect e = std::get<0>(info.param);
                           return std::string(e.species == 0 ? "big" : "small") + "_dt" +
                                  std::to_string(int(std::get<1>(info.param) * 1e6)) + "us";
                         });

TEST(TrayDrive, AmplitudeOfPhysicsMd) {
  const TrayDrive d{1.2, 12.0};
  EXPECT_NEAR(d.amplitude * d.omega(), 90.5, 0.05);
  EXPECT_NEAR(d.amplitude * d.omega() * d.omega() / 981.0, 6.95, 0.01);
  EXPECT_NEAR(d.velocity(0.25 / 12.0), 90.478, 0.001);
  EXPECT_NEAR(d.position(0.0), -1.2, 1e-15);
}

}  // namespace
}  // namespace trayseg::test
