// Initial states: overlap-free up to total area fraction ~0.86 (0.88 only as a
// compressed start, see physics/setup/packing.hpp), reproducible from the seed,
// with the right counts and (for "layers") the right halves.
// Mixed states must stay mixed on the scale of the tray, also where the big
// discs crystallise (above 0.84, see physics/setup/packing.hpp).
#include "app/setup/initial_state.hpp"
#include "physics/reference/neighbor_list.hpp"
#include "physics/analysis/observables.hpp"
#include "physics/setup/packing.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include <fstream>
#include <sstream>

namespace trayseg {
namespace {

double worst_overlap(const DiscState& d, double Lx, double Ly) {
  double worst = -1;
  for (std::size_t i = 0; i < d.size(); ++i) {
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      const double dx = minimum_image_wrapped(d.x[i] - d.x[j], Lx), dy = d.y[i] - d.y[j];
      worst = std::max(worst, (d.diameter[i] + d.diameter[j]) / 2 - std::sqrt(dx * dx + dy * dy));
    }
    worst = std::max(worst, d.diameter[i] / 2 - d.y[i]);
    worst = std::max(worst, d.y[i] + d.diameter[i] / 2 - Ly);
  }
  return worst;
}

// Fewest discs of species sp found in one of the 10 x 10 cm cells of the tray,
// relative to the mean count per cell (1 = evenly spread, 0 = a cell without).
double worst_cell_share(const DiscState& d, int sp, double Lx, double Ly) {
  const int nx = int(Lx / 10), ny = int(Ly / 10);
  std::vector<int> count(std::size_t(nx * ny), 0);
  int total = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.species[i] != sp) continue;
    const int cx = std::min(nx - 1, int(d.x[i] / 10)), cy = std::min(ny - 1, std::max(0, int(d.y[i] / 10)));
    ++count[std::size_t(cy * nx + cx)];
    ++total;
  }
  const double mean = double(total) / double(nx * ny);
  return *std::min_element(count.begin(), count.end()) / mean;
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
  EXPECT_GT(worst_cell_share(a, 0, s.Lx, s.Ly), 0.5);
  EXPECT_GT(worst_cell_share(a, 1, s.Lx, s.Ly), 0.5);
}

// Above 0.80 the event-driven stage packs: it must be as reproducible as the
// soft stage (a quarter tray keeps this quick).
TEST(Packing, DenseStageIsReproducible) {
  PackingRequest rq;
  rq.Lx = 20;
  rq.Ly = 10;
  for (int i = 0; i < 176; ++i) rq.diameter.push_back(1.0);          // area fraction 0.69
  for (int i = 0; i < 70; ++i) rq.diameter.push_back(0.6 + 0.003 * i);  // 0.13
  rq.ylo.assign(rq.diameter.size(), 0.0);
  rq.yhi.assign(rq.diameter.size(), rq.Ly);
  const PackingResult a = pack_discs(rq), b = pack_discs(rq);
  rq.seed = 2;
  const PackingResult c = pack_discs(rq);
  ASSERT_TRUE(a.ok) << a.message;
  EXPECT_GT(a.events, 0u);
  EXPECT_LE(a.max_overlap, 0.0);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, c.x);
  EXPECT_GT(a.area_fraction_reached, 0.81);
}

// 0.85: above random jamming of the mixture (the soft FIRE growth jams
// before it); the big discs form crystalline grains, but both species stay
// spread over the whole tray.
TEST(Packing, AboveRandomJammingStaysMixed) {
  const Scenario s = scene(0.15, 0.70);
  const DiscState a = build_initial_state(s);
  EXPECT_LT(worst_overlap(a, s.Lx, s.Ly), 0.0);
  EXPECT_NEAR(area_fraction(a, 0, s.Lx, s.Ly) + area_fraction(a, 1, s.Lx, s.Ly), 0.85, 0.01);
  EXPECT_GT(worst_cell_share(a, 0, s.Lx, s.Ly), 0.5);
  EXPECT_GT(worst_cell_share(a, 1, s.Lx, s.Ly), 0.5);
}

// Large requests are packed renumbered by tiles (PackingRequest::renumber_from);
// forced on for a bench-sized tray with two discs held in place, the result
// is in the caller's numbering: overlap-free at each disc's own diameter,
// the held discs where they were put, reproducible, and a packing of its
// own (its sums run in another order).
TEST(Packing, RenumberedByTilesIsInTheCallersNumbering) {
  PackingRequest rq;
  for (int i = 0; i < 306; ++i) rq.diameter.push_back(1.0);
  for (int i = 0; i < 687; ++i) rq.diameter.push_back(0.45 + 0.05 * (i % 10));
  const std::size_t n = rq.diameter.size();
  rq.ylo.assign(n, 0.0);
  rq.yhi.assign(n, rq.Ly);
  rq.fixed.assign(n, 0);
  rq.x_fixed.assign(n, 0.0);
  rq.y_fixed.assign(n, 0.0);
  for (std::size_t i : {std::size_t(5), std::size_t(700)}) {
    rq.fixed[i] = 1;
    rq.x_fixed[i] = i == 5 ? 10.0 : 30.5;
    rq.y_fixed[i] = i == 5 ? 10.0 : 3.0;
  }
  const PackingResult plain = pack_discs(rq);
  rq.renumber_from = 0;
  const PackingResult a = pack_discs(rq), b = pack_discs(rq);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(plain.ok) << plain.message;
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, plain.x);
  DiscState d;
  d.resize(n);
  d.x = a.x;
  d.y = a.y;
  d.diameter = rq.diameter;
  EXPECT_LT(worst_overlap(d, rq.Lx, rq.Ly), 0.0);
  EXPECT_EQ(a.x[5], 10.0);
  EXPECT_EQ(a.y[5], 10.0);
  EXPECT_EQ(a.x[700], 30.5);
  EXPECT_EQ(a.y[700], 3.0);
}

// A request above close packing fails, quickly, and says how far it got.
TEST(Packing, ImpossibleRequestReportsTheFractionReached) {
  PackingRequest rq;
  rq.Lx = 10;
  rq.Ly = 10;
  const int n = 119;  // monodisperse D = 1: area fraction 0.935 > 0.9069
  rq.diameter.assign(n, 1.0);
  rq.ylo.assign(n, 0.0);
  rq.yhi.assign(n, 10.0);
  const PackingResult r = pack_discs(rq);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.message.empty());
  EXPECT_GT(r.area_fraction_reached, 0.80);
  EXPECT_LT(r.area_fraction_reached, 0.9069);
  EXPECT_GT(r.events, 0u);
}

// The glass point (0.18, 0.70), total 0.88, is above the densest mixed
// overlap-free state (about 0.857, see packing.hpp; the refusal itself is
// ImpossibleRequestReportsTheFractionReached). A compressed start with
// overlaps below init.max_overlap = 0.05 D reaches 0.88 with both species
// spread over the tray.
TEST(Packing, GlassPointNeedsACompressedStart) {
  Scenario s = scene(0.18, 0.70);
  s.init_max_overlap = 0.05;
  const DiscState a = build_initial_state(s);
  const double worst = worst_overlap(a, s.Lx, s.Ly);
  std::printf("measured: glass compressed start: largest overlap %.4f cm\n", worst);
  EXPECT_GT(worst, 0.0);  // it is a compressed start: overlap-free is out of reach
  EXPECT_LE(worst, 0.05 * 1.0);
  EXPECT_NEAR(area_fraction(a, 0, s.Lx, s.Ly) + area_fraction(a, 1, s.Lx, s.Ly), 0.88, 0.01);
  EXPECT_GT(worst_cell_share(a, 0, s.Lx, s.Ly), 0.0);
  EXPECT_GT(worst_cell_share(a, 1, s.Lx, s.Ly), 0.0);
}

// The depletion scene: two big discs held at a given surface gap in a bath of
// small discs at area fraction 0.6, packed around them without overlap.
TEST(Packing, FixedPairIsHeldAtItsGapInAnOverlapFreeBath) {
  const Scenario s = parse_scenario(
      "[tray]\nLx = 16\nLy = 12\n[species.big]\ncount = 2\n[species.small]\narea_fraction = 0.6\n",
      "pair.toml", {});
  for (double gap : {0.0, 0.35, 1.4}) {
    const DiscState d = build_fixed_pair_state(s, gap);
    ASSERT_EQ(d.size(), 2u + 291u);  // N_s = round(0.6 * 4 * 16 * 12 / (pi * 0.49 * 1.0289))
    EXPECT_EQ(d.fixed[0], 1);
    EXPECT_EQ(d.fixed[1], 1);
    EXPECT_EQ(d.fixed[2], 0);
    EXPECT_NEAR(d.x[1] - d.x[0] - 1.0, gap, 1e-12);
    EXPECT_DOUBLE_EQ(d.y[0], 6.0);
    EXPECT_NEAR(0.5 * (d.x[0] + d.x[1]), 8.0, 1e-12);
    // Overlap-free apart from the pair itself (touching at gap 0).
    DiscState bath = d;
    bath.x.erase(bath.x.begin()); bath.y.erase(bath.y.begin()); bath.diameter.erase(bath.diameter.begin());
    EXPECT_LT(worst_overlap(bath, s.Lx, s.Ly), 0.0) << "gap " << gap;
    bath = d;
    bath.x.erase(bath.x.begin() + 1); bath.y.erase(bath.y.begin() + 1); bath.diameter.erase(bath.diameter.begin() + 1);
    EXPECT_LT(worst_overlap(bath, s.Lx, s.Ly), 0.0) << "gap " << gap;
  }
  EXPECT_THROW(build_fixed_pair_state(s, -0.1), ScenarioError);
  const Scenario three = parse_scenario("[species.big]\ncount = 3\n[species.small]\narea_fraction = 0.6\n",
                                        "three.toml", {});
  EXPECT_THROW(build_fixed_pair_state(three, 0.5), ScenarioError);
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

}  // namespace
}  // namespace trayseg
