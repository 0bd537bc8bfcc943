// Overlap-free initial states at any area fraction up to about 0.88.
//
// Random sequential addition stalls near 0.55. Here discs start at random
// positions with their radii scaled down, and the radii are grown in small
// steps; after each step the overlap energy E = sum 1/2 d^2 (d = overlap) is
// minimised with FIRE (Bitzek et al., PRL 97, 170201, 2006). Below jamming the
// minimum is E = 0, an overlap-free state. Every random number comes from the
// counter-based generator, so the state is a function of the seed alone.
#pragma once

#include "backend.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace trayseg {

struct PackingRequest {
  double Lx = 40, Ly = 20;       // tray (cm): periodic in x, walls at y = 0, Ly
  std::vector<double> diameter;  // D of each disc (cm)
  std::vector<double> ylo, yhi;  // band each disc must stay in (cm): walls of the packing
  std::uint64_t seed = 1;
  double gap = 1e-3;             // smallest surface gap left between discs and walls, relative to D (1)
};

struct PackingResult {
  bool ok = false;
  std::vector<double> x, y;      // centres (cm)
  double max_overlap = 0;        // largest overlap / D left at the true radii (1)
  std::uint64_t iterations = 0;  // FIRE iterations used
  std::string message;           // why it failed, if it did
};

PackingResult pack_discs(const PackingRequest& request);

}  // namespace trayseg
