// The failure guard of the run loop (issue 8): a state that is not finite,
// a disc outside the tray, or an overlap above a bound stops the run with a
// message naming the disc, the step, the backend and the likely cause.
//
// Checks and bounds:
//   - every x, y, vx, vy finite, and every speed at most `max_speed`;
//   - x in [0, Lx) (every backend wraps x; outside means a defect), and the
//     centre y in [-wall_margin, Ly + wall_margin]: a centre beyond a wall
//     face means the disc is more than half through the wall;
//   - the largest overlap / min(D_i, D_j) (walls count with D_i) at most
//     `max_overlap`. Healthy runs stay far below it: the reference reaches
//     ~1e-3 D at the paper's dt, Box2D 0.06 D at dt 1e-3 (box2d notes); a
//     compressed start (init.max_overlap) is allowed twice its own overlap.
#pragma once

#include "physics/backend.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace trayseg {

struct GuardLimits {
  double max_overlap = 0.5;  // overlap / min(D_i, D_j) that stops the run (1)
  double wall_margin = 0.0;  // how far a centre may lie beyond a wall face (cm)
  // Speed that stops the run (cm/s): 1 km/s, 1000 times the tray's velocity
  // amplitude (90 cm/s); only a blown-up state or a hostile initial state
  // moves that fast (and Box2D's float velocities overflow near 1e38).
  double max_speed = 1e5;
};

// The limits of a run: max_overlap = max(0.5, 2 init_max_overlap).
GuardLimits guard_limits(double init_max_overlap);

struct GuardTrip {
  std::size_t disc = 0;   // index (0-based; the dump's id is disc + 1)
  std::string what;       // what is wrong with it, with the numbers
  std::string cause;      // the likely cause and what to try
};

// NaN/inf and positions. `backend` is Backend::name() (the advice names its keys).
std::optional<GuardTrip> check_state(const DiscState& s, const Model& m, const std::string& backend,
                                     const GuardLimits& limits);

// Overlaps: `max_overlap` is Diagnostics::max_overlap as the backend measured
// it; above the limit, the disc and its partner are found in `s` (all pairs).
std::optional<GuardTrip> check_overlap(const DiscState& s, const Model& m, const std::string& backend,
                                       double max_overlap, const GuardLimits& limits);

// "disc 17 (dump id 18, small) at step 1200 (t = 0.0072 s), backend reference: <what>; likely cause: <cause>"
std::string describe(const GuardTrip& trip, const DiscState& s, std::uint64_t step, double t,
                     const std::string& backend);

}  // namespace trayseg
