// Analysis measures of a disc state (physics.md, "Analysis definitions"):
// the segregation order parameter, the structure factor of the big discs,
// and the per-disc position difference of two states. Pure functions of
// (DiscState, Lx, Ly): x is periodic with length Lx (minimum image), y lies
// between the walls y = 0 and y = Ly. Species 0 = big, 1 = small. Every disc
// counts, held-fixed ones included. cgs units (cm).
#pragma once

#include "backend.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trayseg {

// dx taken to its periodic image closest to 0: the result is in [-Lx/2, Lx/2].
double minimum_image(double dx, double Lx);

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
struct SegregationOptions {
  double neighbour_factor = 1.2;  // neighbour cut-off in units of the contact distance (1)
  int shuffles = 4;               // label permutations averaged for the baseline (>= 1)
  std::uint64_t seed = 1;         // keys the permutations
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

}  // namespace trayseg
