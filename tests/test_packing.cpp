// Initial states: overlap-free up to total area fraction 0.88, reproducible
// from the seed, with the right counts and (for "layers") the right halves.
#include "dump.hpp"
#include "initial_state.hpp"
#include "neighbor_list.hpp"
#include "observables.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace trayseg {
namespace {

double worst_overlap(const DiscState& d, double Lx, double Ly) {
  double worst = -1;
  for (std::size_t i = 0; i < d.size(); ++i) {
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      const double dx = minimum_image(d.x[i] - d.x[j], Lx), dy = d.y[i] - d.y[j];
      worst = std::max(worst, (d.diameter[i] + d.diameter[j]) / 2 - std::sqrt(dx * dx + dy * dy));
    }
    worst = std::max(worst, d.diameter[i] / 2 - d.y[i]);
    worst = std::max(worst, d.y[i] + d.diameter[i] / 2 - Ly);
  }
  return worst;
}

Scenario scene(double phis, double phib, const std::string& kind = "mixed", std::uint64_t seed = 1) {
  return parse_scenario("[species.big]\narea_fraction = " + std::to_string(phib) +
                            "\n[species.small]\narea_fraction = " + std::to_string(phis) +
                            "\n[init]\nkind = \"" + kind + "\"\n[run]\nseed = " + std::to_string(seed) + "\n",
                        "test.toml", {});
}

TEST(Packing, StripesPointIsOverlapFreeAndReproducible) {
  const Scenario s = scene(0.34, 0.30);
  const DiscState a = build_initial_state(s), b = build_initial_state(s);
  EXPECT_EQ(std::count(a.species.begin(), a.species.end(), 0), 306);
  EXPECT_EQ(std::count(a.species.begin(), a.species.end(), 1), 687);
  EXPECT_LT(worst_overlap(a, s.Lx, s.Ly), 0.0);
  EXPECT_EQ(state_hash(a), state_hash(b));
  const DiscState c = build_initial_state(scene(0.34, 0.30, "mixed", 2));
  EXPECT_NE(state_hash(a), state_hash(c));
  // Small diameters: mean 0.7, sd 0.119, cut at 3 sd.
  double sum = 0, sum2 = 0, lo = 1e9, hi = 0;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.species[i] != 1) continue;
    sum += a.diameter[i]; sum2 += a.diameter[i] * a.diameter[i]; ++n;
    lo = std::min(lo, a.diameter[i]); hi = std::max(hi, a.diameter[i]);
  }
  EXPECT_NEAR(sum / n, 0.7, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.119, 0.01);
  EXPECT_GE(lo, 0.7 - 3 * 0.119);
  EXPECT_LE(hi, 0.7 + 3 * 0.119);
  EXPECT_NEAR(area_fraction(a, 1, s.Lx, s.Ly), 0.34, 0.02);
}

TEST(Packing, GlassPointReachesTotalAreaFraction088) {
  const Scenario s = scene(0.18, 0.70);
  const DiscState a = build_initial_state(s);
  EXPECT_LT(worst_overlap(a, s.Lx, s.Ly), 0.0);
  EXPECT_NEAR(area_fraction(a, 0, s.Lx, s.Ly) + area_fraction(a, 1, s.Lx, s.Ly), 0.88, 0.01);
}

TEST(Packing, LayersKeepSpeciesInTheirHalves) {
  const Scenario s = scene(0.30, 0.30, "layers");
  const DiscState a = build_initial_state(s);
  EXPECT_LT(worst_overlap(a, s.Lx, s.Ly), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double r = a.diameter[i] / 2;
    if (a.species[i] == 0) EXPECT_LE(a.y[i] + r, 10.0);
    else EXPECT_GE(a.y[i] - r, 10.0);
  }
}

TEST(Dump, WriteThenReadIsExact) {
  const Scenario s = scene(0.10, 0.10);
  const DiscState a = build_initial_state(s);
  std::ostringstream os;
  write_dump_frame(os, 1.5, 250000, s.Lx, s.Ly, a);
  write_dump_frame(os, 3.0, 500000, s.Lx, s.Ly, a);
  const std::string path = ::testing::TempDir() + "/trayseg_dump_test.lammpstrj";
  { std::ofstream(path) << os.str(); }
  const auto frames = read_dump(path);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].step, 500000u);
  EXPECT_EQ(frames[1].time, 3.0);
  EXPECT_EQ(frames[1].Lx, s.Lx);
  EXPECT_EQ(state_hash(frames[1].discs), state_hash(a));
  EXPECT_EQ(frames[1].discs.diameter, a.diameter);
  EXPECT_EQ(frames[1].discs.species, a.species);
}

}  // namespace
}  // namespace trayseg
