// Internal to physics/setup: stage 2 of pack_discs (packing.hpp), the
// event-driven Lubachevsky-Stillinger growth of hard discs with swap moves
// (hard_disc_growth.cpp). Stage 1, the soft growth with FIRE, and the
// choice between the stages are in packing.cpp.
#pragma once

#include "physics/model/noise.hpp"
#include "physics/setup/packing.hpp"

#include <cstdint>
#include <vector>

namespace trayseg::packing_detail {

struct HardDiscGrowth {
  bool reached = false;       // s = 1 reached without overlap
  double s = 0;               // largest radius scale reached (1); 0 if no random start could be placed
  std::uint64_t events = 0;   // collisions, wall hits and cell crossings (1)
  std::vector<double> x, y;   // centres in [0, Lx) x band (cm)
};

// Random sequential addition at a reduced radius scale, then growth of the
// radii r_final (cm, gap margin included) to scale s = 1 or until jammed;
// phi_final is the area fraction at s = 1 (1). A deterministic function of
// the request and rng.
HardDiscGrowth grow_hard_discs(const PackingRequest& rq, const std::vector<double>& r_final, double phi_final,
                               const CounterRng& rng);

}  // namespace trayseg::packing_detail
