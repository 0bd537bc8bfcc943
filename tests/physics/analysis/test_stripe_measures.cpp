// The real-space stripe profile and its bands (stripe_profile), the
// coarse-grained order parameter (coarse_segregation) and the one-cut-off
// variant of the old order parameter (SegregationOptions::cutoff), on built
// states: equal and unequal bands, bands with noise, a band across the
// periodic seam, random mixtures, layers.
#include "app/io/dump.hpp"
#include "app/studies/analyze.hpp"
#include "tests/helpers.hpp"
#include "physics/analysis/analysis.hpp"
#include "physics/setup/packing.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace trayseg::test {
namespace {

constexpr double kLx = 40, kLy = 20;

struct Spec {
  double width;  // (cm)
  bool big;
};

// Bands along x from x = x0 on, in order, each filled with columns of
// discs that tile it: big discs (D = 1) in floor(width / 1) columns, small
// ones (D = 0.7) in floor(width / 0.7), evenly spaced across the band (a
// column every width / columns, half that from the band's edges); rows 1.05
// cm (big) and 0.75 cm (small) apart. The widths must add up to kLx.
DiscState banded(const std::vector<Spec>& bands, double x0 = 0) {
  DiscState d;
  double left = x0;
  for (const Spec& b : bands) {
    const double row = b.big ? 1.05 : 0.75, D = b.big ? 1.0 : 0.7;
    const int columns = std::max(1, int(std::floor(b.width / D + 1e-9)));
    const double s = b.width / columns;
    for (int c = 0; c < columns; ++c)
      for (double y = 0.5 * row + 0.05; y <= kLy - 0.5 * D + 1e-9; y += row) {
        double x = std::fmod(left + (c + 0.5) * s, kLx);
        if (x < 0) x += kLx;
        add_disc(d, b.big ? 0 : 1, D, x, y, 0, 0);
      }
    left += b.width;
  }
  return d;
}

// Noise on a built state: every centre moved by up to `shift` (cm, uniform
// in x and y), and `swaps` pairs of one big and one small disc exchanging
// species and diameter.
DiscState noisy(DiscState d, double shift, int swaps, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-shift, shift);
  for (std::size_t i = 0; i < d.size(); ++i) {
    d.x[i] = std::fmod(d.x[i] + u(rng) + kLx, kLx);
    d.y[i] = std::min(kLy, std::max(0.0, d.y[i] + u(rng)));
  }
  std::vector<std::size_t> big, small;
  for (std::size_t i = 0; i < d.size(); ++i) (d.species[i] == 0 ? big : small).push_back(i);
  std::shuffle(big.begin(), big.end(), rng);
  std::shuffle(small.begin(), small.end(), rng);
  for (int k = 0; k < swaps && k < int(std::min(big.size(), small.size())); ++k) {
    std::swap(d.species[big[k]], d.species[small[k]]);
    std::swap(d.diameter[big[k]], d.diameter[small[k]]);
  }
  return d;
}

// Discs at random positions with random labels (a big fraction `big`);
// overlaps allowed: only the labels' arrangement matters here.
DiscState random_mixture(std::size_t n, double big, unsigned seed, double Ly = kLy) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0, kLx), uy(0.5, Ly - 0.5), u01(0, 1);
  DiscState d;
  for (std::size_t i = 0; i < n; ++i) {
    const bool b = u01(rng) < big;
    add_disc(d, b ? 0 : 1, b ? 1.0 : 0.7, ux(rng), uy(rng), 0, 0);
  }
  return d;
}

std::vector<double> widths(const StripeProfile& p, bool big) {
  std::vector<double> w;
  for (const Band& b : p.bands)
    if (b.big == big) w.push_back(b.width);
  std::sort(w.begin(), w.end());
  return w;
}

// "b12.70(9.1) s6.10(5.0) ...": species, width (cm), peak (standard errors).
std::string describe(const StripeProfile& p) {
  std::string t;
  for (const Band& b : p.bands) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s%.2f(%.1f) ", b.big ? "b" : "s", b.width, b.peak_error);
    t += buf;
  }
  return t;
}

// Band widths within `tol` cm of the expected ones (both sorted).
void expect_widths(const std::vector<double>& got, std::vector<double> want, double tol) {
  std::sort(want.begin(), want.end());
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k], want[k], tol) << "band " << k;
}

// Stripe profile --------------------------------------------------------------

TEST(StripeProfile, EqualBandsCountAndWidths) {
  const DiscState d = banded({{5, true}, {5, false}, {5, true}, {5, false}, {5, true}, {5, false}, {5, true}, {5, false}});
  const StripeProfile p = stripe_profile(d, kLx);
  EXPECT_EQ(p.count, 4);
  EXPECT_EQ(big_structure_factor(d, kLx, kLy).m_star, 4);
  expect_widths(widths(p, true), {5, 5, 5, 5}, 0.3);
  expect_widths(widths(p, false), {5, 5, 5, 5}, 0.3);
  EXPECT_NEAR(p.big_mean + p.small_mean, 10.0, 1e-9);  // the widths fill the tray
  EXPECT_EQ(p.x.size(), 160u);
  EXPECT_DOUBLE_EQ(p.bin_width, 0.25);
  std::printf("measured: equal bands: big widths %.2f-%.2f, small %.2f-%.2f cm\n", p.big_min, p.big_max,
              p.small_min, p.small_max);
}

// The case: bands of 13, 6 and 3 cm, where argmax S(k_x) is not the
// number of stripes.
const std::vector<Spec> kUnequal = {{13, true}, {6, false}, {6, true}, {6, false}, {3, true}, {6, false}};

TEST(StripeProfile, UnequalBandsWhereTheStructureFactorMisleads) {
  const DiscState d = banded(kUnequal);
  const StripeProfile p = stripe_profile(d, kLx);
  const int m_star = big_structure_factor(d, kLx, kLy).m_star;
  EXPECT_NE(m_star, 3);  // the premise: S(k_x) alone miscounts these
  EXPECT_EQ(p.count, 3);
  expect_widths(widths(p, true), {13, 6, 3}, 0.5);
  expect_widths(widths(p, false), {6, 6, 6}, 0.5);
  EXPECT_NEAR(p.big_max, 13, 0.5);
  EXPECT_NEAR(p.big_min, 3, 0.5);
  std::printf("measured: bands 13/6/3 cm: stripe_count_rs %d, m* %d; big widths %.2f %.2f %.2f cm\n", p.count,
              m_star, widths(p, true)[0], widths(p, true)[1], widths(p, true)[2]);
}

TEST(StripeProfile, UnequalBandsWithNoise) {
  const DiscState clean = banded(kUnequal);
  for (unsigned seed = 1; seed <= 8; ++seed) {
    // Displacements up to 0.4 cm, and 10% of the big discs swapped with small ones.
    std::size_t nb = 0;
    for (auto s : clean.species) nb += s == 0;
    const DiscState d = noisy(clean, 0.4, int(nb / 10), seed);
    const StripeProfile p = stripe_profile(d, kLx);
    EXPECT_EQ(p.count, 3) << "seed " << seed << ": bands " << describe(p);
    if (p.count != 3) continue;
    expect_widths(widths(p, true), {13, 6, 3}, 1.0);
    expect_widths(widths(p, false), {6, 6, 6}, 1.0);
  }
}

TEST(StripeProfile, BandAcrossTheSeamCountsOnce) {
  // A 6-cm big band from x = 37 to x = 3, across x = 0 (big and small
  // widths balanced, so that the mean is the level at the interfaces and
  // the edges sit on them; analysis.hpp).
  const DiscState d = banded({{6, true}, {6, false}, {8, true}, {8, false}, {6, true}, {6, false}}, 37);
  const StripeProfile p = stripe_profile(d, kLx);
  EXPECT_EQ(p.count, 3);
  ASSERT_EQ(p.bands.size(), 6u);
  const Band& seam = p.bands.back();  // the band starting last, near x = 37
  EXPECT_TRUE(seam.big);
  EXPECT_NEAR(seam.start, 37, 0.5);
  EXPECT_NEAR(seam.width, 6, 0.5);
  std::printf("measured: seam band start %.2f width %.2f cm; bands %s\n", seam.start, seam.width, describe(p).c_str());
  // Shifting the state along x moves the bands, not their widths.
  for (double shift : {3.0, 11.7, 25.25}) {
    DiscState s = d;
    for (auto& x : s.x) x = std::fmod(x + shift, kLx);
    const StripeProfile q = stripe_profile(s, kLx);
    EXPECT_EQ(q.count, 3) << "shift " << shift;
    expect_widths(widths(q, true), widths(p, true), 0.2);
    expect_widths(widths(q, false), widths(p, false), 0.2);
  }
}

TEST(StripeProfile, NarrowOrFaintBandsMerge) {
  // One column of big discs (1.05 cm) inside a wide small band.
  const DiscState d = banded({{10, true}, {12, false}, {1.05, true}, {16.95, false}});
  const StripeProfile p = stripe_profile(d, kLx);
  ASSERT_EQ(p.count, 1);  // the column merges into the small-rich band around it
  expect_widths(widths(p, false), {40 - widths(p, true)[0]}, 1e-9);
  StripeProfileOptions fine;
  fine.min_band_width = 0.5;
  fine.significance = 0;
  const StripeProfile q = stripe_profile(d, kLx, fine);
  EXPECT_EQ(q.count, 2) << describe(q);  // without the two criteria it stands
  std::printf("measured: one big column in a small band: %s\n", describe(q).c_str());
  // Without a significance threshold, a random mixture has many bands ...
  StripeProfileOptions none;
  none.significance = 0;
  const DiscState mix = random_mixture(1000, 0.3, 7);
  EXPECT_GE(stripe_profile(mix, kLx, none).count, 2);
  // ... and with one, none.
  EXPECT_EQ(stripe_profile(mix, kLx).count, 0);
}

TEST(StripeProfile, RandomMixturesAndLayersHaveNoStripes) {
  int false_bands = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) false_bands += stripe_profile(random_mixture(1000, 0.3, seed), kLx).count;
  EXPECT_EQ(false_bands, 0);
  // Layers parallel to x: big below y = 10, small above: a flat profile.
  DiscState layers;
  for (double x = 0.525; x < kLx; x += 1.05)
    for (double y = 0.55; y < 10; y += 1.05) add_disc(layers, 0, 1.0, x, y, 0, 0);
  for (double x = 0.375; x < kLx; x += 0.75)
    for (double y = 10.4; y < kLy - 0.35; y += 0.75) add_disc(layers, 1, 0.7, x, y, 0, 0);
  const StripeProfile p = stripe_profile(layers, kLx);
  EXPECT_EQ(p.count, 0);
  EXPECT_TRUE(p.bands.empty());
  EXPECT_TRUE(std::isnan(p.big_mean));
  // Segregated, but y = 10 cuts the fourth of the 7 cell rows (2.86 cm):
  // about 1 - 1/7.
  const double cg = coarse_segregation(layers, kLx, kLy).order;
  EXPECT_GT(cg, 0.8);
  EXPECT_LT(cg, 0.95);
}

TEST(StripeProfile, EdgeCases) {
  EXPECT_EQ(stripe_profile(DiscState{}, kLx).count, 0);
  DiscState only_big = banded({{40, true}});
  EXPECT_EQ(stripe_profile(only_big, kLx).count, 0);
  StripeProfileOptions bad;
  bad.smoothing = 0;
  EXPECT_THROW(stripe_profile(only_big, kLx, bad), std::invalid_argument);
}

// Coarse-grained order parameter ------------------------------------------------

TEST(CoarseSegregation, RandomLabelsGiveZeroOnAverage) {
  // The baseline is the exact mean for labels permuted at random: the mean
  // over many permutations of one set of positions is 0 within its error.
  DiscState d = random_mixture(1000, 0.3, 3);
  std::mt19937_64 rng(11);
  std::vector<double> v;
  for (int k = 0; k < 200; ++k) {
    std::shuffle(d.species.begin(), d.species.end(), rng);
    v.push_back(coarse_segregation(d, kLx, kLy).order);
  }
  double mean = 0, var = 0;
  for (double x : v) mean += x / double(v.size());
  for (double x : v) var += (x - mean) * (x - mean) / double(v.size() - 1);
  const double sem = std::sqrt(var / double(v.size()));
  EXPECT_LT(std::fabs(mean), 4 * sem) << "mean " << mean << " sem " << sem;
  EXPECT_LT(std::sqrt(var), 0.1);
  std::printf("measured: order_cg of random labels: %.4f +- %.4f (sd %.3f)\n", mean, sem, std::sqrt(var));
}

TEST(CoarseSegregation, SeparatedStripesAndCells) {
  // Two bands of 20 cm: the interfaces at x = 0 and 20 are cell edges (16 x
  // 8 cells of 2.5 cm), so every cell is pure: exactly 1.
  CoarseSegregationOptions o;
  o.cell = 2.5;
  const DiscState half = banded({{20, true}, {20, false}});
  const CoarseSegregation c = coarse_segregation(half, kLx, kLy, o);
  EXPECT_EQ(c.nx, 16);
  EXPECT_EQ(c.ny, 8);
  EXPECT_DOUBLE_EQ(c.cell_x, 2.5);
  EXPECT_NEAR(c.order, 1.0, 1e-12);
  EXPECT_NEAR(c.variance, c.variance_segregated, 1e-12);
  // Stripes of 5 cm: also cell-aligned, 1; shifted by half a cell, every
  // cell straddles an interface half and half, the worst case for 5-cm
  // stripes: about 0.5, still far above mixed.
  const std::vector<Spec> s5 = {{5, true}, {5, false}, {5, true}, {5, false}, {5, true}, {5, false}, {5, true}, {5, false}};
  EXPECT_NEAR(coarse_segregation(banded(s5), kLx, kLy, o).order, 1.0, 1e-12);
  const double shifted = coarse_segregation(banded(s5, 1.25), kLx, kLy, o).order;
  EXPECT_NEAR(shifted, 0.5, 0.1);
  // The default cells (3 D_b: 13 x 7 cells of 3.08 x 2.86 cm) do not align.
  const CoarseSegregation d = coarse_segregation(banded(s5), kLx, kLy);
  EXPECT_EQ(d.nx, 13);
  EXPECT_EQ(d.ny, 7);
  EXPECT_GT(d.order, 0.4);
  EXPECT_LT(d.order, 1.0);
  std::printf("measured: order_cg of 5-cm stripes, default cells: %.3f\n", d.order);
  std::printf("measured: order_cg of 5-cm stripes, 2.5-cm cells aligned 1, shifted half a cell %.3f\n", shifted);
}

TEST(CoarseSegregation, Undefined) {
  EXPECT_TRUE(std::isnan(coarse_segregation(DiscState{}, kLx, kLy).order));
  EXPECT_TRUE(std::isnan(coarse_segregation(banded({{40, true}}), kLx, kLy).order));
  CoarseSegregationOptions bad;
  bad.cell = 0;
  EXPECT_THROW(coarse_segregation(banded({{40, true}}), kLx, kLy, bad), std::invalid_argument);
}

// The size bias of the per-pair cut-off, on a packed random mixture ------------

// The paper's mixture (0.34, 0.30) packed on a 20 x 10 tray (FIRE, mixed).
DiscState packed_mixture(std::uint64_t seed, double Lx, double Ly) {
  PackingRequest r;
  r.Lx = Lx;
  r.Ly = Ly;
  r.seed = seed;
  const int nb = int(std::lround(0.30 * Lx * Ly / (kPi * 0.25)));
  const int ns = int(std::lround(0.34 * Lx * Ly / (kPi * 0.25 * 0.49 * (1 + 0.17 * 0.17))));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.7, 0.119);
  std::vector<std::uint8_t> species;
  for (int i = 0; i < nb; ++i) { r.diameter.push_back(1.0); species.push_back(0); }
  for (int i = 0; i < ns; ++i) {
    double D = g(rng);
    while (std::fabs(D - 0.7) > 3 * 0.119) D = g(rng);
    r.diameter.push_back(D);
    species.push_back(1);
  }
  for (double D : r.diameter) { r.ylo.push_back(0); r.yhi.push_back(Ly); (void)D; }
  const PackingResult p = pack_discs(r);
  EXPECT_TRUE(p.ok) << p.message;
  DiscState d;
  for (std::size_t i = 0; i < r.diameter.size(); ++i) add_disc(d, species[i], r.diameter[i], p.x[i], p.y[i], 0, 0);
  return d;
}

TEST(OrderParameters, PackedRandomMixture) {
  // The old order parameter reads above 0 on a packed random mixture (its
  // big-big shell is wider than its big-small one), one cut-off for every
  // pair and the coarse-grained one read about 0.
  const double Lx = 40, Ly = 20;
  double old_sum = 0, cg_sum = 0, cut_sum = 0;
  const int seeds = 3;
  for (int s = 1; s <= seeds; ++s) {
    const DiscState d = packed_mixture(std::uint64_t(s), Lx, Ly);
    SegregationOptions one;
    one.cutoff = 1.2;
    const double old = segregation_order(d, Lx, Ly).order, cut = segregation_order(d, Lx, Ly, one).order;
    const double cg = coarse_segregation(d, Lx, Ly).order;
    std::printf("measured: packed (0.34, 0.30) seed %d: order %.3f, order_cut %.3f, order_cg %.3f\n", s, old, cut, cg);
    old_sum += old;
    cut_sum += cut;
    cg_sum += cg;
  }
  // Measured: order 0.050, 0.075, 0.086 against order_cut -0.008, 0.014,
  // 0.012 (seeds 1-3): the size bias is there, but small at rest.
  EXPECT_GT((old_sum - cut_sum) / seeds, 0.03);
  EXPECT_LT(std::fabs(cut_sum / seeds), 0.03);
  EXPECT_LT(std::fabs(cg_sum / seeds), 0.03);
}

// trayseg analyze reports them beside m* ------------------------------------

TEST(StripeMeasuresAnalyze, ColumnsAndBandsOfTheUnequalBands) {
  namespace fs = std::filesystem;
  const fs::path dir = empty_dir("stripe_measures");
  const DiscState d = banded(kUnequal);
  {
    std::ofstream f(dir / "dump.lammpstrj");
    write_dump_frame(f, 0.0, 0, kLx, kLy, d);
  }
  AnalyzeOptions o;
  o.input = dir.string();
  const AnalyzeResult r = analyze(o);
  std::ifstream csv(r.csv);
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  auto cells = [](const std::string& line) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    return c;
  };
  const auto h = cells(header), v = cells(row);
  ASSERT_EQ(h.size(), v.size());
  auto at = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    EXPECT_NE(it, h.end()) << name;
    return it == h.end() ? std::string() : v[std::size_t(it - h.begin())];
  };
  const StripeProfile p = stripe_profile(d, kLx);
  EXPECT_EQ(at("stripe_count_rs"), "3");
  EXPECT_EQ(at("m_star"), "4");
  EXPECT_NEAR(std::stod(at("big_band_max")), p.big_max, 1e-6);
  EXPECT_NEAR(std::stod(at("big_band_min")), p.big_min, 1e-6);
  EXPECT_NEAR(std::stod(at("small_band_mean")), p.small_mean, 1e-6);
  EXPECT_NEAR(std::stod(at("order_cg")), coarse_segregation(d, kLx, kLy).order, 1e-8);
  const std::string bands = at("bands");  // "b12.76 s6.12 ...": three big-rich bands
  EXPECT_EQ(std::count(bands.begin(), bands.end(), 'b'), 3);
  std::ifstream js(r.json);
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["bands_final"].size(), 6u);
  EXPECT_EQ(j["final"]["stripe_count_rs"], 3);
  EXPECT_EQ(j["options"]["stripe_smoothing"], 1.0);
  fs::remove_all(dir);
}

// analysis.json's stationarity: the discs of the three unequal stripe pairs
// with their labels shuffled (no stripes) for 200 s, then the stripes to
// 600 s (frames every 10 s, no drive: every frame counts). Stationary since
// 200 s with a 300-s window; not with the default, 500 s.
TEST(StripeMeasuresAnalyze, StationaritySinceTheLastChangeOfTheStripeCount) {
  namespace fs = std::filesystem;
  const fs::path dir = empty_dir("stationarity");
  const DiscState three = banded(kUnequal);
  DiscState mixed = three;
  std::vector<std::size_t> order(mixed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(7));
  for (std::size_t i = 0; i < order.size(); ++i) {
    mixed.species[i] = three.species[order[i]];
    mixed.diameter[i] = three.diameter[order[i]];
  }
  ASSERT_EQ(stripe_profile(mixed, kLx).count, 0);
  ASSERT_EQ(stripe_profile(three, kLx).count, 3);
  {
    std::ofstream f(dir / "dump.lammpstrj");
    for (int k = 0; k <= 60; ++k) write_dump_frame(f, 10.0 * k, std::uint64_t(k), kLx, kLy, k < 20 ? mixed : three);
  }
  AnalyzeOptions o;
  o.input = dir.string();
  o.stationary_window = 300;
  const auto stationarity_of = [&](const AnalyzeOptions& opt) {
    std::ifstream js(analyze(opt).json);
    return nlohmann::json::parse(js)["stationarity"];
  };
  const auto s = stationarity_of(o);
  EXPECT_EQ(s["stationary"], true) << s.dump();
  EXPECT_EQ(s["since"], 200.0);
  EXPECT_EQ(s["stripe_count"], 3);
  EXPECT_EQ(s["frames"], 61);
  EXPECT_EQ(s["window"], 300.0);
  o.stationary_window = AnalyzeOptions{}.stationary_window;
  EXPECT_EQ(o.stationary_window, 500);
  const auto w = stationarity_of(o);
  EXPECT_EQ(w["stationary"], false) << w.dump();
  EXPECT_TRUE(w["since"].is_null());
  EXPECT_NE(w["reason"].get<std::string>().find("stripe count changes"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trayseg::test
