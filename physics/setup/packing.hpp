// Overlap-free initial states, as dense as a mixed state allows: about 0.86
// total area fraction for the paper's mixtures (see below; not 0.88).
//
// Two stages, both deterministic functions of the seed (every random number
// comes from the counter-based generator):
//
// 1. Up to area fraction 0.80: discs start at random positions with their
//    radii scaled down, and the radii grow in steps of 1%; after each step
//    the overlap energy E = sum 1/2 d^2 (d = overlap) is minimised with FIRE
//    (Bitzek et al., PRL 97, 170201, 2006). Below jamming the minimum is
//    E = 0, an overlap-free state. Fast (0.1 s for 1000 discs at 0.64); the
//    state is an amorphous, well mixed packing.
//
// 2. Denser, or if stage 1 fails: Lubachevsky-Stillinger growth, i.e.
//    event-driven molecular dynamics of hard discs whose radii grow in time,
//    with swap moves (two discs of different diameter exchange places when
//    both fit). Stage 1 jams at 0.85 (random jamming of these mixtures);
//    here the discs keep moving while they grow, so the big discs can order.
//    About 5 s for 1000 discs at 0.85. It gives up when the reduced pressure
//    shows the discs jammed, or after 10^4 events per disc (about 12 s for
//    1000 discs).
//
// What the dense states look like. Above about 0.84 the big discs form
// crystalline (hexagonal) grains, aligned with a wall where they touch one,
// and the small discs sit in the grain boundaries: a network of small-disc
// channels one to three discs wide, spread over the whole tray (each 10 x 10
// cm region holds at least half its share of either species). That is as far
// as density goes while the species stay mixed on the scale of the tray:
// stage 2 jams at 0.857 for (Phi_s, Phi_b) = (0.18, 0.70) and at 0.862 for
// (0.10, 0.78); runs three times longer, or with four times more swaps,
// reached 0.865 at most.
//
// Total area fraction 0.88 at (0.18, 0.70) is out of reach for any mixed
// state: a perfect crystal of the 713 big discs alone takes 617 cm^2 (area
// fraction 0.9069), and the small discs at random close packing (0.84) need
// 171 cm^2 more: 789 of the 800 cm^2, which leaves 11 cm^2 (9.5 with the gap
// margin) for all interfaces, grain boundaries, wall layers and the mismatch
// of 40 discs per row with the 40 cm period (40 D (1 + gap) > 40). So 0.88
// needs the species separated on the scale of the tray; even from a
// hand-made layered start (big crystal below, small discs above) this growth
// jams at 0.880 (0.882 with the margin, where the target is 0.885). The
// packer does not build segregated states; it reports the area fraction it
// reached instead (PackingResult::area_fraction_reached).
#pragma once

#include "physics/backend.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace trayseg {

struct PackingRequest {
  double Lx = 40, Ly = 20;       // tray (cm): periodic in x, walls at y = 0, Ly
  std::vector<double> diameter;  // D of each disc (cm)
  std::vector<double> ylo, yhi;  // band each disc must stay in (cm): walls of the packing
  std::uint64_t seed = 1;        // keys the random placement (integer, no unit)
  double gap = 1e-3;             // smallest surface gap left between discs and walls, relative to D (1)
  // Largest overlap / D accepted when no overlap-free state is reached (1).
  // 0: refuse. > 0: a "compressed start": the jammed hard-disc state is
  // scaled to the true radii and its overlap energy minimised with FIRE;
  // the spring-dashpot dynamics then pushes the overlaps apart in a few
  // contact times. The only way to a mixed state above ~0.86 (see above).
  double max_overlap = 0;
  // Discs held in place, e.g. the depletion scene's pair: they keep their
  // true size and centre while the others grow and move around them. Only
  // the soft stage handles them (total area fraction up to 0.80).
  std::vector<std::uint8_t> fixed;   // empty, or one entry per disc: 1 = held
  std::vector<double> x_fixed, y_fixed;  // centres of the held discs (cm); others' entries unused
  // From this many discs on (discs), the soft stage works on the discs
  // renumbered by 4 cm tiles of their start positions, so that neighbours
  // on the tray are near in memory; the result is in the caller's
  // numbering. The start positions are numbered at random, so a large
  // tray's neighbours are otherwise cache misses. The renumbered sums run
  // in another order, so the packing differs in its bits (it is as random
  // and as dense): below the threshold the index order is kept, and every
  // scene of this project (at most ~16,000 discs) packs as it always did.
  // Measured on the bench scene, CPU s of one thread: 999,451 discs in
  // 135 s renumbered against 266 s; 99,251 discs in 10.6 s against 12.9 s
  // (docs/speed.md).
  std::size_t renumber_from = 200000;
};

struct PackingResult {
  bool ok = false;
  std::vector<double> x, y;      // centres (cm)
  double max_overlap = 0;        // largest overlap / D left at the true radii (1)
  std::uint64_t iterations = 0;  // FIRE iterations used (stage 1)
  std::uint64_t events = 0;      // collisions, wall hits and cell crossings of stage 2 (1)
  double area_fraction_reached = 0;  // at the true diameters: the requested one if ok, else where it jammed (1)
  bool compressed = false;       // ok only thanks to max_overlap: overlaps up to max_overlap remain
  std::string message;           // why it failed, if it did
};

PackingResult pack_discs(const PackingRequest& request);

}  // namespace trayseg
