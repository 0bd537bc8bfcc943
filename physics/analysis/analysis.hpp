// Analysis measures of a disc state (physics.md, "Analysis definitions"):
// the segregation order parameters, the structure factor of the big discs and
// the stripe pattern, the real-space stripe profile and its bands, the pair
// correlation g(r) of the big discs and its liquid/crystal test, the bond
// order psi_6, the stroboscopic mean-square displacement, like-species
// cluster shapes, the interface of a layered state with its Fourier modes and
// growth rate, the potential of a mean force, and the per-disc position
// difference of two states. Pure functions of (DiscState, Lx, Ly): x is
// periodic with length Lx (minimum image), y lies between the walls y = 0 and
// y = Ly. Species 0 = big, 1 = small. Every disc counts, held-fixed ones
// included, unless a measure says otherwise. cgs units (cm, s). Pair searches
// use a cell grid (O(N)); S_x costs O(N m_max).
//
// Two segregation order parameters (both: labels at random ~0, fully
// segregated 1). Measured (issue 21; 40 x 20 trays, reference backend, dt
// 2.5e-5 s, last frame; old / order_cut / order_cg):
//   packed random mixtures, t = 0: (0.34, 0.30) 0.04-0.09 / -0.02-0.01 /
//     -0.01-0.01; the M points' initial states -0.01-0.27 / -0.14-0.15 /
//     -0.06-0.08 (dilute: few discs per shell and per cell)
//   driven M points (0.05, 0.10), (0.10, 0.10), (0.10, 0.30), (0.10, 0.50),
//     seeds 1-2, after 5 s: 0.39-0.75 / -0.05-0.55 / 0.04-0.22
//   stripes (0.34, 0.30), seeds 1 and 5, 50-87 s: 0.80-0.87 / 0.70-0.75 /
//     0.41-0.54
//   layers (init.kind = "layers", 0.34, 0.30) driven 5 s: 0.97 / 0.95 / 0.90
// - order (segregation_order, the column "order"): big discs' like-neighbour
//   fraction within 1.2 x the contact distance of each pair, against the same
//   graph with shuffled labels. Kept for its history (REPRODUCTION.md). Its
//   cut-off depends on the pair: 1.2 cm for big-big, 1.02 cm for big-small,
//   so a big disc's shell holds more big neighbours than shuffled labels
//   give. With one cut-off (1.2 cm) for every pair (order_cut) the reading
//   drops by 0.06 at rest and by 0.2-0.4 under the drive, where the small
//   discs' oscillation keeps them out of the narrow big-small margin: the
//   issue's diagnosis, but only part of it. The rest is real: under the drive
//   the big discs gather in small clusters (order_cut and order_cg > 0), with
//   the big fraction uniform across y (no wall layer).
// - order_cg (coarse_segregation, the column "order_cg"): the composition
//   variance over cells of 3 D_b against its exact value for labels
//   permuted at random and its value for pure cells. No shell, so no size
//   bias, and cells of 3 D_b average over the clusters of a few big discs
//   that driven mixed states hold (cells of 2, 2.5, 4 D_b gave M points up to
//   0.41, 0.28, 0.12 and stripes down to 0.63, 0.53, 0.34). The sweep's
//   classification uses it (sweep.hpp).
#pragma once

#include "physics/backend.hpp"
#include "physics/model/geometry.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace trayseg {


// ---------------------------------------------------------------------------
// Segregation order parameter.
//
// Neighbours: discs i != j with centre distance (minimum image in x, plain y)
// r_ij < neighbour_factor (D_i + D_j) / 2.
// like(labels) = mean, over the big discs that have at least one neighbour, of
// (big neighbours) / (neighbours). Big discs without any neighbour do not count.
// The baseline like_shuffled is like() of the same positions and neighbour
// graph (diameters stay where they are) with the species labels of all discs
// permuted at random: a Fisher-Yates shuffle whose draws are
// CounterRng(seed).uniform01(shuffle, disc, NoiseStream::Shuffle), averaged
// over `shuffles` permutations (deterministic for a given seed).
//   order = (like - like_shuffled) / (1 - like_shuffled)
// so a mixed state gives ~0 (its fluctuation is about 1/sqrt(big discs x
// neighbours)), and a state where no big disc touches a small one gives 1.
// order is NaN when it is undefined: no big disc with a neighbour, or
// like_shuffled = 1 (no small disc to mix with).
// With cutoff > 0, one distance for every pair instead: neighbours are the
// discs with r_ij < cutoff (cm), whatever their species (a diagnostic of the
// size bias of the per-pair cut-off; analyze's column order_cut uses 1.2 D_b).
struct SegregationOptions {
  double neighbour_factor = 1.2;  // neighbour cut-off in units of the contact distance (1)
  int shuffles = 4;               // label permutations averaged for the baseline (permutations, >= 1)
  std::uint64_t seed = 1;         // keys the permutations (integer, no unit)
  double cutoff = 0;              // one cut-off for every pair (cm); 0 = neighbour_factor x contact
                                  // (last member: {factor, shuffles, seed} keeps its meaning)
};

struct Segregation {
  double order = 0;            // normalised: mixed 0, fully segregated 1 (1)
  double like = 0;             // big fraction among the neighbours of big discs (1)
  double like_shuffled = 0;    // the same with shuffled labels (1)
  std::size_t big_counted = 0; // big discs with at least one neighbour
};

Segregation segregation_order(const DiscState& d, double Lx, double Ly,
                              const SegregationOptions& options = {});

// ---------------------------------------------------------------------------
// Coarse-grained segregation order parameter (order_cg).
//
// Cells: nx = max(1, round(Lx / (cell D_b))) by ny = max(1, round(Ly / (cell
// D_b))) equal cells tiling the tray (D_b = mean big diameter; each disc in
// the cell of its centre). cell = 3: the top of physics.md's 2-3 D_b, about
// 11 discs per cell at (0.34, 0.30), no wider than the narrowest stripes (~3
// cm); the best separation of driven M points from stripes among 2, 2.5, 3
// and 4 D_b (above).
// With N discs, N_b big, x = N_b / N, and n_c discs, b_c big in cell c:
//   V        = (1/N) sum_c (b_c - n_c x)^2 / n_c      (number-weighted
//              variance of the big fraction over the occupied cells)
//   V_seg    = x (1 - x)                              (every cell pure)
//   V_random = x (1 - x) (1/N) sum_c (N - n_c) / (N - 1)
//              (the exact mean of V when the labels are permuted at random
//              over the discs: hypergeometric cell counts)
//   order_cg = (V - V_random) / (V_seg - V_random)
// so labels at random give 0 on average (fluctuation ~ sqrt(2 cells) / (N
// (1 - V_random / V_seg))) and pure cells give 1. Stripes or layers whose
// interfaces cut through cells read a little below 1. NaN when undefined: no
// big or no small disc, or V_seg = V_random (every disc alone in its cell, or
// all in one cell).
struct CoarseSegregationOptions {
  double cell = 3.0;  // target cell side in units of D_b (1)
};

struct CoarseSegregation {
  double order = 0;                // (V - V_random) / (V_seg - V_random) (1)
  double variance = 0;             // V (1)
  double variance_random = 0;      // V_random (1)
  double variance_segregated = 0;  // V_seg (1)
  int nx = 0, ny = 0;              // cells along x and y
  double cell_x = 0, cell_y = 0;   // cell sides (cm)
  std::size_t occupied = 0;        // cells holding at least one disc
};

CoarseSegregation coarse_segregation(const DiscState& d, double Lx, double Ly,
                                     const CoarseSegregationOptions& options = {});

// ---------------------------------------------------------------------------
// Real-space stripe profile along x and its bands (stripe_count_rs).
//
// Profile: bins of width w = Lx / n, n = max(1, round(Lx / bin_width)), over
// the full tray height; n_j discs, nb_j big in bin j (by centre). Periodic
// Gaussian smoothing, K_k = exp(-(k w)^2 / (2 smoothing^2)) for |k| <= 4
// smoothing / w (bin indices mod n):
//   f_j = sum_k K_k nb_{j+k} / sum_k K_k n_{j+k}   (big number fraction)
// with the binomial standard error of f_j for labels at random,
//   e_j = sqrt(x (1 - x) sum_k K_k^2 n_{j+k}) / sum_k K_k n_{j+k},  x = N_b / N
// (infinite, and f_j = x, where the kernel holds no disc). Defaults: w =
// 0.25 cm (a quarter of D_b: binning the centres moves an edge by 0.125 cm
// at most); smoothing 1 cm = D_b (one big disc: a 1-cm column of big discs
// is the finest feature that means anything, and the discrete disc centres
// are smoothed away; a sine of wavelength 6 cm, bands of 3 cm, keeps 58% of
// its amplitude).
// Bands: the runs of f_j > x (big-rich) and f_j <= x (small-rich) around the
// ring, each edge at the crossing of x interpolated linearly between bin
// centres, so a band across x = 0 is one band. A band is weak when it is
// narrower than min_band_width or its peak, max_j |f_j - x| / e_j over its
// bins, is below `significance` standard errors; the weakest (the lowest
// min(width / min_band_width, peak / significance)) merges with its two
// neighbours into one band of theirs, repeatedly, until no band is weak or
// one band is left (then there are none: a uniform profile). count = the
// big-rich bands = stripe pairs, the real-space counterpart of m*. An edge
// between two pure regions lies on the interface when x equals the big
// fraction there, n_b / (n_b + n_s) of the two sides' number densities
// (equal big and small widths); otherwise it moves towards the side of the
// minority by up to ~0.5 cm (0.25 cm on the 13/6/3-cm test). Defaults:
// min_band_width 2 cm (two big-disc columns; the narrowest real band seen is
// ~3 cm; one column of big discs reads 1.8 cm wide); significance 4 (a
// smoothed random mixture crosses its mean every ~4.4 smoothing; at 4
// standard errors no band stood in 40 random mixtures, nor in any frame of
// the driven M points; the built 6-8 cm bands of the tests peak at 8-11).
struct StripeProfileOptions {
  double bin_width = 0.25;      // target bin width along x (cm)
  double smoothing = 1.0;       // Gaussian standard deviation of the smoothing (cm)
  double min_band_width = 2.0;  // narrower bands merge into their neighbours (cm)
  double significance = 4.0;    // smallest band peak that stands alone (binomial standard errors)
};

struct Band {
  double start = 0;      // left edge, in [0, Lx) (cm)
  double width = 0;      // (cm)
  bool big = false;      // big-rich (f above x)
  double peak = 0;       // max |f - x| over the band (1)
  double peak_error = 0; // max |f - x| / e over the band (standard errors)
};

struct StripeProfile {
  std::vector<double> x;         // bin centres (cm)
  std::vector<double> fraction;  // smoothed big number fraction f_j (1)
  std::vector<double> error;     // its binomial standard error e_j (1)
  double mean = 0;               // x = N_b / N (1); NaN without discs
  double bin_width = 0;          // w (cm)
  std::vector<Band> bands;       // after merging, by start
  int count = 0;                 // big-rich bands (stripe pairs)
  double big_mean = 0, big_min = 0, big_max = 0;        // big-rich band widths (cm); NaN without bands
  double small_mean = 0, small_min = 0, small_max = 0;  // small-rich band widths (cm); NaN likewise
};

StripeProfile stripe_profile(const DiscState& d, double Lx, const StripeProfileOptions& o = {});

// ---------------------------------------------------------------------------
// Structure factor of the big discs (N_b of them).
//
// Along x (periodic): S_x(m) = |sum_j exp(-i k_x x_j)|^2 / N_b at
// k_x = 2 pi m / Lx, m = 1..mx_max. An ideal gas gives <S_x> = 1; n equally
// spaced stripes of big discs perpendicular to x give a peak at m = n. The
// peak m* = argmax_m S_x(m) is the number of stripe pairs (big + small), the
// wavelength Lx / m*.
//
// Along y (walls): exp(-i k_y y) is not the right mode between walls (a
// uniform state has <exp(-i pi m y / Ly)> = 2 / (i pi m) for odd m, so its
// S_y would grow like N_b). The cosine (wall, Neumann) modes are used instead,
// on the band the centres can reach, u_j = (y_j - D_j/2) / (Ly - D_j)
// clamped to [0, 1]:
//   S_y(m) = 2 |sum_j cos(pi m u_j)|^2 / N_b,   k_y = pi m / (Ly - D_j)
// (= pi m / Ly for point discs). A state uniform in its band gives <S_y> = 1
// exactly, like S_x. Stripes perpendicular to x give S_x(m*) >> S_y(all m);
// layers parallel to x (big below, small above) give a large S_y(1).
//
// mx_max = 0 picks floor(Lx / (2 D_b)), my_max = 0 picks floor(Ly / D_b)
// (wavelengths down to 2 D_b; D_b = mean big diameter), each at least 1.
struct StructureFactor {
  std::vector<double> Sx;   // Sx[m - 1] = S_x(m), m = 1..mx_max (1)
  std::vector<double> Sy;   // Sy[m - 1] = S_y(m), m = 1..my_max (1)
  int m_star = 0;           // argmax_m S_x(m) (lowest m on ties); 0 without big discs
  double wavelength = 0;    // Lx / m_star (cm); 0 without big discs
  double Sx_peak = 0;       // S_x(m_star) (1)
  int my_star = 0;          // argmax_m S_y(m)
  double Sy_peak = 0;       // S_y(my_star) (1)
  std::size_t count = 0;    // big discs N_b
};

StructureFactor big_structure_factor(const DiscState& d, double Lx, double Ly, int mx_max = 0,
                                     int my_max = 0);

// ---------------------------------------------------------------------------
// Per-disc distance between two states of the same discs (same order):
// |r_i^a - r_i^b| with minimum image in x. Throws std::invalid_argument when
// the sizes differ.
struct PositionDifference {
  double mean = 0;  // mean over discs (cm); 0 for no discs
  double max = 0;   // largest (cm)
};

PositionDifference position_difference(const DiscState& a, const DiscState& b, double Lx);

// ---------------------------------------------------------------------------
// Stripe count, wavelength and orientation, from big_structure_factor.
//
// m_star and wavelength are those of the structure factor (S_x peak: m* stripe
// pairs, lambda = Lx / m*). The orientation compares the S_x peak with the
// peak of the wall-mode profile along y, S_y:
//   Perpendicular (stripes perpendicular to x, modulated along x): S_x peak
//     >= threshold and S_x peak > S_y peak;
//   Parallel (layers parallel to x, modulated along y): S_y peak >=
//     threshold and S_y peak > S_x peak;
//   None otherwise.
// threshold = max(significance, significance_fraction N_b). An ideal gas has
// P(S_x(m) > 20) = e^-20 per mode; the fraction term keeps the coherent
// layering of big discs at the walls (S_y ~ 2 n_wall^2 / N_b, ~0.01 N_b at
// (0.34, 0.30)) from reading as layers on long trays. Full-contrast stripes
// give S ~ 0.4 N_b.
enum class StripeOrientation { None, Perpendicular, Parallel };
const char* to_string(StripeOrientation o);  // "none", "perpendicular", "parallel"

struct StripeOptions {
  double significance = 20;             // smallest S peak that counts (1)
  double significance_fraction = 0.05;  // ... and at least this times N_b (1)
};

struct StripePattern {
  int m_star = 0;           // stripe pairs along x (S_x peak); 0 without big discs
  double wavelength = 0;    // Lx / m_star (cm)
  double Sx_peak = 0, Sy_peak = 0;  // (1)
  int my_star = 0;          // wall mode of the S_y peak
  double threshold = 0;     // the significance threshold used (1)
  StripeOrientation orientation = StripeOrientation::None;
};

StripePattern stripe_pattern(const StructureFactor& f, double Lx, const StripeOptions& o = {});

// ---------------------------------------------------------------------------
// Pair correlation g(r) of the big discs (species 0; D_b = their mean
// diameter), 2D, x periodic (minimum image, r_max <= Lx/2), walls in y.
//
// Wall correction by the clipped annulus: the big centres can reach the band
// y in [a, b] = [D_b/2, Ly - D_b/2]. For reference disc i the ideal-gas
// count in bin [r1, r2) is rho A_i, rho = (N_b - 1) / (Lx (b - a)) and A_i =
// integral_{r1}^{r2} 2 pi r f(r, y_i) dr, where f is the fraction of the
// circle of radius r about (x_i, y_i) that lies inside the band (exact arcsin
// formula; the integral by Simpson's rule; y_i clamped into the band). Every
// big disc is a reference; each pair counts once for each of its discs:
//   g(bin) = pairs(bin) / sum_i rho A_i(bin),
// so an ideal gas (uniform in the band) gives <g> = 1 at every r, near the
// walls included. g_error is the Poisson estimate sqrt(2 pairs) / expected
// (sqrt(2 / expected) for an empty bin): exact for an ideal gas, too small for
// correlated states. Sums over frames: add() (same binning) adds the pair
// counts and the expected counts.
struct PairCorrelationOptions {
  double bin_width = 0.05;  // bin width in units of D_b (1)
  double r_max = 4.0;       // largest r in units of D_b (1); capped at Lx/2
};

struct PairCorrelation {
  double D_b = 0;                // mean big diameter (cm)
  double bin_width = 0;          // (cm)
  std::vector<double> r;         // bin centres (cm)
  std::vector<double> pairs;     // ordered pairs counted in each bin
  std::vector<double> expected;  // ideal-gas count of ordered pairs
  std::vector<double> g;         // pairs / expected (1)
  std::vector<double> g_error;   // Poisson standard error of g (1)
  std::size_t count = 0;         // big discs (summed over added frames)
  std::size_t frames = 0;        // states summed

  // Adds another g(r) of the same binning; throws std::invalid_argument if it differs.
  void add(const PairCorrelation& other);
};

PairCorrelation big_pair_correlation(const DiscState& d, double Lx, double Ly,
                                     const PairCorrelationOptions& o = {});

// Peaks and the liquid/crystal test (the paper's LS/CS: a crystal has a peak
// at sqrt(3) D besides D and 2D). All on the smoothed g_s = (g_{k-1} + 2 g_k
// + g_{k+1}) / 4 with its propagated Poisson error s_s; r in units of D_b. A
// peak's position is the centre of the bin of the largest raw g among its
// bin and the two next to it (good to a bin width), its height g_s.
//   peaks: local maxima of g_s (above the left bin, not below the right one)
//     with g_s > 1 + max(0.1, 3 s_s).
//   first peak: the highest g_s in [0.8, 1.3].
//   sqrt(3) peak: the highest local maximum of g_s in [1.60, 1.86] (sqrt(3) =
//     1.732; lattice spacings up to 1.07 D_b), followed by a second peak, the
//     highest g_s in (r_sqrt3, 2.25], with the dip = min g_s between them.
//     It counts (has_sqrt3_peak) when both peaks exceed the dip by at least
//     max(0.1, 3 sqrt(s_peak^2 + s_dip^2)) (a split second peak; a liquid
//     has one second peak near 1.9-2 D_b) and the sqrt(3) peak exceeds 1.
//   phase: None when the first peak is below 1 + max(0.2, 3 s_s) (no
//     structure: gas); Crystal when has_sqrt3_peak; Liquid otherwise.
enum class Structure { None, Liquid, Crystal };
const char* to_string(Structure s);  // "none", "liquid", "crystal"

struct GrPeak {
  double r = 0;       // position (units of D_b)
  double height = 0;  // smoothed g there (1)
  double error = 0;   // its Poisson error (1)
};

struct StructureTest {
  std::vector<GrPeak> peaks;
  GrPeak first;                 // highest in [0.8, 1.3] D_b
  GrPeak sqrt3;                 // the sqrt(3) candidate (height 0 if none)
  GrPeak second;                // the peak after it (height 0 if none)
  double dip = 0;               // min g_s between sqrt3 and second (1)
  double sqrt3_prominence = 0;  // min(sqrt3, second) - dip (1); 0 without a candidate
  bool has_sqrt3_peak = false;
  Structure phase = Structure::None;
};

StructureTest classify_structure(const PairCorrelation& g);

// ---------------------------------------------------------------------------
// Bond order psi_6 of the big discs. Neighbours: big discs i != j with
// centre distance < cutoff_factor (D_i + D_j) / 2 (1.4: between the first
// shell at D and the second at sqrt(3) D of a touching triangular lattice;
// about the first minimum of g(r) in dense liquids). For each big disc j with
// at least one neighbour, psi6_j = (1/n_j) sum_k exp(6 i theta_jk), theta_jk
// the angle of r_k - r_j to the x axis (minimum image in x).
//   global = |mean_j psi6_j|   (1 for one perfect lattice, ~0 for a gas or
//                               for grains of different orientation)
//   local  = mean_j |psi6_j|   (1 for perfect local order anywhere)
// over the big discs with a neighbour (counted); NaN when none has one.
struct BondOrder {
  double global = 0;            // (1)
  double local = 0;             // (1)
  double mean_neighbours = 0;   // mean n_j over the counted discs (1)
  std::size_t counted = 0;
};

BondOrder big_bond_order(const DiscState& d, double Lx, double Ly, double cutoff_factor = 1.4);

// ---------------------------------------------------------------------------
// Stroboscopic mean-square displacement: add() one state per drive period
// (the same phase of the tray each time), the same discs in the same order.
// Positions read from dumps or backends are wrapped into [0, Lx); add()
// unwraps x by the minimum image between successive samples, so it assumes
// that no disc moves more than Lx/2 along x between two samples. y is not
// periodic. msd = mean over discs not held fixed of |r_i - r_i(first
// sample)|^2 (cm^2), no centre-of-mass correction; also per species (NaN for
// a species without moving discs).
struct MSDValue {
  double all = 0, big = 0, small = 0;  // (cm^2)
};

class StroboscopicMSD {
 public:
  explicit StroboscopicMSD(double Lx);
  // Throws std::invalid_argument when the number of discs changes.
  void add(const DiscState& s);
  std::size_t samples() const { return samples_; }
  MSDValue value() const;  // after the last add(); 0 after the first sample, NaN before any

 private:
  double Lx_;
  std::size_t samples_ = 0;
  std::vector<double> x0_, y0_, xu_, yu_, xlast_;
  std::vector<std::uint8_t> species_, fixed_;
};

// Stroboscopic frames: the samples for StroboscopicMSD, one definition for
// every command (analyze, sweep). A frame at time t (s) is stroboscopic when
//   |p - round(p)| <= tolerance,   p = (t - t_ref) * frequency,
// i.e. within `tolerance` drive periods of a whole number of periods after
// t_ref (the first frame's time). Dump frames fall on whole time steps: an
// interval that is not a whole number of steps is rounded to one, and the
// difference adds up frame after frame. A 0.5 s interval at dt = 6e-6 is
// 83333 steps, 0.499998 s, 2.4e-5 periods short at 12 Hz per frame. The
// default tolerance, 0.02 periods, takes such frames for the first ~800
// frames (400 s), and leaves out frames at other phases of the drive (a
// quarter period off is 0.25). With no drive (frequency <= 0: amplitude or
// frequency 0) every frame is stroboscopic; with a drive, a frame of unknown
// time (t or t_ref not finite) is not.
inline constexpr double kStroboscopicTolerance = 0.02;  // (drive periods)

bool is_stroboscopic(double t, double t_ref, double frequency,
                     double tolerance = kStroboscopicTolerance);

// The indices k with is_stroboscopic(t[k], t[0], frequency, tolerance).
std::vector<std::size_t> stroboscopic_frames(const std::vector<double>& t, double frequency,
                                             double tolerance = kStroboscopicTolerance);

// ---------------------------------------------------------------------------
// Like-species clusters and their shape (the no-noise scene: big-disc
// clusters elongated along x).
//
// Two discs of `species` belong to one cluster when their centre distance is
// < contact_factor (D_i + D_j) / 2 (minimum image in x); clusters are the
// connected components. Only clusters of >= min_size discs are kept. Within a
// cluster, x is unwrapped along a spanning tree of the contacts (minimum
// image per contact); a cluster whose contacts do not close under that
// unwrapping spans the whole periodic length (wraps = true: a band around
// the tray), has no finite shape and is left out of the shape averages.
// Gyration tensor of the cluster's area, equal weight per disc: G = (1/n)
// sum_i [(r_i - r_c)(r_i - r_c)^T + (D_i^2 / 16) I] (the second term is a
// disc's own second moment, so a straight line of discs has a finite width).
// Eigenvalues l1 >= l2:
//   elongation = sqrt(l1 / l2) (1 for a round cluster),
//   angle = direction of the major axis, degrees in (-90, 90], 0 = along x.
// Averages over the kept non-wrapping clusters, weighted by cluster size n:
//   mean_elongation = sum n sqrt(l1/l2) / sum n,
//   cos2theta = sum n cos(2 angle) / sum n (+1 all along x, -1 all along y),
//   anisotropy_x = sum n G_xx / sum n G_yy (> 1: elongated along x).
struct ClusterOptions {
  int species = 0;              // 0 = big, 1 = small
  double contact_factor = 1.2;  // contact cut-off in units of (D_i + D_j)/2 (1)
  std::size_t min_size = 10;    // smallest cluster kept (discs)
};

struct ClusterShape {
  std::size_t size = 0;
  double cx = 0, cy = 0;            // centroid, cx in [0, Lx) (cm)
  double gxx = 0, gyy = 0, gxy = 0; // gyration tensor (cm^2)
  double l1 = 0, l2 = 0;            // its eigenvalues, l1 >= l2 (cm^2)
  double elongation = 1;            // sqrt(l1 / l2) (1)
  double angle = 0;                 // major axis to x (degrees)
  bool wraps = false;               // spans the periodic length
};

struct ClusterStats {
  std::vector<ClusterShape> clusters;  // those with >= min_size discs, largest first
  std::size_t shaped = 0;              // of them, not wrapping
  std::size_t wrapping = 0;            // of them, wrapping
  std::size_t discs_in_kept = 0;       // discs in the kept clusters
  double mean_elongation = 0;          // NaN when no cluster has a shape
  double cos2theta = 0;                // NaN likewise
  double anisotropy_x = 0;             // NaN likewise
};

ClusterStats like_species_clusters(const DiscState& d, double Lx, double Ly,
                                   const ClusterOptions& o = {});

// ---------------------------------------------------------------------------
// Interface h(x) of a layered state (the shear-instability scene: big in y <
// 10, small above).
//
// Bins of width Lx / round(Lx / bin_width) along x. The lower species is the
// one with the lower mean y over the whole state (big_below). In each bin, h
// is the step that best separates the two species: it minimises (lower-
// species discs above h) + (upper-species discs below h), counting discs by
// their centres; ties are resolved by the mean of the midpoints of all
// optimal gaps between consecutive discs. For a clean profile that is the
// midpoint between the highest lower-species and the lowest upper-species
// disc, i.e. where the composition crosses 1/2. A bin without discs of both
// species is invalid; for the Fourier sums invalid bins take the value
// interpolated linearly (periodically) between the nearest valid bins.
//   amplitude[m-1] = |h_m| = (2 / n_bins) |sum_b (h_b - mean) exp(-2 pi i m x_b / Lx)|
// for m = 1..m_max, so that h = h0 + a sin(2 pi m x / Lx + phi) gives |h_m| =
// a (reduced by the bin average, sinc(pi m / n_bins), not corrected: 0.9 at
// m = n_bins / 4). m_max = 0 picks n_bins / 4 (wavelengths >= 4 bins).
struct InterfaceOptions {
  double bin_width = 1.0;  // target bin width along x (cm)
  int m_max = 0;           // highest Fourier mode (0: n_bins / 4)
};

struct Interface {
  std::vector<double> x;            // bin centres (cm)
  std::vector<double> h;            // interface height, NaN in invalid bins (cm)
  std::size_t invalid = 0;          // bins without both species
  bool big_below = true;
  double mean = 0;                  // mean h over valid bins (cm)
  double width = 0;                 // rms of h - mean over valid bins (cm)
  std::vector<double> amplitude;    // |h_m|, m = 1..m_max (cm); NaN if no bin is valid
  int m_strongest = 0;              // argmax |h_m|
  double strongest_amplitude = 0;   // (cm)
};

Interface layer_interface(const DiscState& d, double Lx, double Ly, const InterfaceOptions& o = {});

// Growth rate of one mode: least-squares slope of ln a(t) against t over the
// samples with t0 <= t <= t1 and a > 0 (rate in 1/s), with its standard
// error from the residuals (NaN with fewer than 3 points; rate NaN with fewer
// than 2).
struct GrowthFit {
  int m = 0;                  // the mode (set by fastest_growing_mode)
  double rate = 0;            // (1/s)
  double rate_error = 0;      // (1/s)
  std::size_t points = 0;
  double amplitude_start = 0, amplitude_end = 0;  // fitted a at the first and last point used (cm)
};

GrowthFit fit_growth_rate(const std::vector<double>& t, const std::vector<double>& a, double t0,
                          double t1);

// The median of a sample: its middle value, or the mean of the two middle
// ones for an even count. NaN for an empty sample.
double median(std::vector<double> v);

// The fastest mode from a time series of spectra (spectra[k][m-1] = |h_m| at
// t[k]): every mode's rate by fit_growth_rate over [t0, t1]; among the modes
// whose amplitude at the last sample of the window is at least 3 times the
// median amplitude over all modes there (above the noise floor), the one with
// the largest rate (all modes if none qualifies). m = 0 when nothing fits.
GrowthFit fastest_growing_mode(const std::vector<double>& t,
                               const std::vector<std::vector<double>>& spectra, double t0,
                               double t1);

// ---------------------------------------------------------------------------
// Stationarity of a run (issue 21): when has the stripe pattern stopped
// changing? From the frames' times t_k (s, increasing), real-space stripe
// counts n_k (stripe_profile) and coarse-grained order o_k
// (coarse_segregation), one value per frame.
//
// A stretch [t_s, t_end] (t_end = the last frame) is stationary when
//   t_end - t_s >= window,
//   n at t_s equals the stretch's most frequent count n*, and the frames
//     with n = n* are at least `agreement` of the stretch's frames (short
//     flickers during a merger or at a band's significance limit pass),
//   the means of o over the stretch's first and second halves (split at
//     its middle time) differ by at most `order_drift`.
// The run is stationary since the earliest such t_s (a frame time). The
// window is a property of the scene, not of one run: it must be longer than
// the longest stretch a coarsening run held one count before changing again
// (REPRODUCTION.md, "Coarsening", gives the window of the stripes scene and
// the runs behind it: seed 5 held 5 stripe pairs from ~70 to 525 s, so the
// default window is 500 s). Not stationary: the frames span less than the
// window, or no stretch passes; `reason` says which test the last window
// failed.
struct StationarityOptions {
  double window = 500.0;      // shortest stationary stretch, ending at the last frame (s)
  double agreement = 0.9;     // least share of the stretch's frames at its count n* (1)
  double order_drift = 0.05;  // largest change of mean order_cg between the stretch's halves (1)
};

struct Stationarity {
  bool stationary = false;
  double since = std::numeric_limits<double>::quiet_NaN();  // t_s (s); NaN when not stationary
  int count = -1;           // n* of the stretch (of the last window when not stationary)
  double share = 0;         // its frames' share at n* (1)
  double order_mean = 0;    // mean o over the stretch (1)
  double order_change = 0;  // second half's mean o minus the first half's (1)
  std::string reason;       // empty when stationary
};

// Throws std::invalid_argument when the three series differ in length, t is
// not increasing or an option is out of range (window > 0, agreement in
// (0, 1], order_drift >= 0).
Stationarity stationarity(const std::vector<double>& t, const std::vector<int>& count,
                          const std::vector<double>& order, const StationarityOptions& o = {});

// The series stationarity() reads, gathered frame by frame (analyze from
// its rows, sweep from a run's dump): a frame whose time is not after the
// last one kept, or whose order is not finite, is left out.
class StationarySeries {
 public:
  void add(double t, int stripe_count, double order_cg);
  std::size_t size() const { return t_.size(); }
  Stationarity result(const StationarityOptions& o) const { return stationarity(t_, count_, order_, o); }

 private:
  std::vector<double> t_, order_;
  std::vector<int> count_;
};

// ---------------------------------------------------------------------------
// Mean force between two fixed discs and its potential (the depletion scene).
//
// line_of_centres_force: with e = (r_2 - r_1) / |r_2 - r_1| (minimum image in
// x), F = ((F_2 - F_1) . e) / 2 (dyn): positive pushes the discs apart
// (repulsion), negative pulls them together.
double line_of_centres_force(double x1, double y1, double x2, double y2, double f1x, double f1y,
                             double f2x, double f2y, double Lx);

// V(r_k) = integral_{r_k}^{r_max} F dr (trapezoidal rule), so F = -dV/dr and
// V(r_max) = V(r.back()) = 0 (erg for dyn and cm). r strictly increasing, same
// length as F, at least one point; throws std::invalid_argument otherwise.
std::vector<double> potential_from_mean_force(const std::vector<double>& r,
                                              const std::vector<double>& F);

// ---------------------------------------------------------------------------
// Cheap measures for extra columns of series.csv, in this order:
// order (segregation_order, default options), m_star, stripe_wavelength (cm),
// Sx_peak, Sy_peak, stripe_orientation (0 none, 1 perpendicular, 2 parallel),
// psi6_global, psi6_local, then (added later, at the end so that older
// readers keep their columns) stripe_count_rs (stripe_profile count),
// big_band_mean (mean big-rich band width, cm; NaN without bands), order_cg
// (coarse_segregation). O(N) apart from S_x, O(N_b m_max).
std::vector<std::pair<std::string, double>> live_measures(const DiscState& d, const Model& m);

}  // namespace trayseg
