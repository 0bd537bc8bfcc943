// The Box2D 2.4.1 backend (issue 3): discs as Box2D bodies on a kinematic tray.
//
// Units inside Box2D: 1 length unit = 1 cm, 1 mass unit = 1 g, seconds. The
// Debian library's tolerances are compiled for "metres", so here
// b2_linearSlop = 0.005 cm (the overlap Box2D leaves at rest),
// b2_polygonRadius = 0.01 cm (the skin of the wall boxes, compensated),
// b2_maxTranslation = 2 cm per b2World::Step (faster bodies are silently
// clamped: the backend counts such steps in Box2DStats::clamped).
//
// One model step of dt (the splitting, first order in dt):
//   1. O: the exact drag-and-noise update of tray_bath.hpp over the whole
//      step [t_n, t_n + dt], once per disc, keyed by (seed, n, disc index):
//      the same noise history as the reference backend;
//   2. S: `substeps` calls of b2World::Step(dt / substeps): contact impulses
//      (restitution e, no friction), then the drift x += h v, then Box2D's
//      position correction of overlaps (positions only); after each Step the
//      wall and fixed-disc impulses are read from the solved manifolds;
//   3. between steps: wrap x (with hysteresis) and add or remove ghost
//      fixtures at the periodic seam.
// A free disc's velocity is exact at the step ends at any dt, as in the
// reference. Its position is the symplectic-Euler sum x_{n+1} = x_n + dt
// v_{n+1}: the displacement leads by a phase w dt / 2 and its amplitude is
// off by (w dt)^2 / 24 (2.4e-4 at dt = 1e-3 s). The coupling between
// contacts and the bath is split at first order in dt (O then S); a
// symmetric split would need two noise draws per step and break the shared
// noise history.
//
// Precision: Box2D stores positions and velocities as float. Velocities in
// float are harmless here (relative 6e-8). Positions are also kept in double
// (double_positions): after each Step, X += h v + (Box2D's overlap
// correction), and the body is reset to the float nearest X when Box2D's own
// float sum has rounded away from it; read_state reports X. Without it a slow
// body far from the origin loses displacement to rounding (see the option).
//
// Periodic x (Box2D has none). World coordinates are centred on the tray,
// x_w = x - Lx/2, y_w = y - Ly/2 (float positions are most precise near 0:
// the worst spacing is that of Lx/2, 1.9e-6 cm at Lx = 40). A disc whose
// x_w < -Lx/2 + w_ghost carries a second circle fixture ("ghost") at local
// offset (+Lx, 0) on the same body: density 0 (mass unchanged), its own
// collision category that collides with primary disc fixtures only; walls
// collide with primaries only; ghost-ghost pairs never collide. Since Lx is
// much larger than two diameters, at most one image of a pair can touch:
// every physical pair is represented exactly once, and an impulse across the
// seam acts on the real bodies, so momentum and velocities are those of the
// bulk. fixedRotation is mandatory (a ghost's lever arm is Lx). A disc is
// wrapped by SetTransform (between steps only: the world is locked in Step)
// when x_w leaves [-Lx/2 - h, Lx/2 + h), h = wrap_hysteresis; the ghost strip
// width is w_ghost = h + D_max + ghost_margin, and a ghost is removed only
// beyond w_ghost + ghost_margin, where it cannot touch anything.
//
// Checkpoints (save/restore; Box2D 2.4.1 has no snapshot API). Restored
// exactly: the step (hence the tray phase and the noise keys), Box2D's float
// positions and velocities, the double-precision positions, the fixed flags,
// which discs carry a ghost fixture, the wall and fixed-disc impulse
// accumulators and the counters of Box2DStats. Not restored: Box2D's contact
// list (manifolds, the warm-start impulses that only warm_starting uses),
// its broadphase tree and island order; restore() builds a new world with
// the bodies in construction order, and contacts are found afresh at the
// next Step. A restore is a function of the blob alone (two restores of one
// blob continue with the same bits). Against the uninterrupted run: discs
// without contacts continue bit-identically (test), and so may dilute states
// (a 130-disc run resumed at step 410 stayed identical to 12 s; one resumed
// at step 790 departed within 40 s); where a disc has several contacts at
// once, the solver visits them in another order, the rounding differs
// (1.9e-9 cm after one step at (0.34, 0.30), dt 1e-3) and chaos amplifies it
// (0.2 cm after 100 steps, a few cm after 1000). tests/physics/box2d/test_box2d_checkpoint.cpp
// and tests/app/driver/test_reliability.cpp measure it.
#pragma once

#include "physics/backend.hpp"

#include <cstdint>
#include <memory>

namespace trayseg {

// Settings of this backend; every tunable with its unit.
struct Box2DOptions {
  // Contact-solver velocity iterations per Step (1). Isolated pairs are exact
  // with any count >= 1; 8 is Box2D's default. Probes: 4 saves ~10% of the
  // time, more iterations did not help dense states.
  int velocity_iterations = 8;
  // Position-correction iterations per Step (1): push overlaps back to
  // b2_linearSlop; positions only, no effect on velocities. Box2D's default.
  int position_iterations = 3;
  // b2World::Step calls per model step dt (1). Each covers dt / substeps with
  // one drag-and-noise update per model step. Contacts are found one Step
  // late with overlap up to v_n dt / substeps: substeps > 1 is for dense
  // states at a coarse dt (the noise keeps its dt). Raises the
  // b2_maxTranslation speed limit to 2 cm * substeps / dt.
  int substeps = 1;
  // Reuse the last Step's impulses as a start (Box2D's warm starting) (bool).
  // Off: with e = 0.8 it injected energy and blew up dense states in probes
  // (Phi >= 0.8), and it is not needed for convergence at 8 iterations here.
  bool warm_starting = false;
  // Box2D's continuous collision (time of impact) against the walls (bool).
  // Off: the walls are wall_thickness thick and no body moves more than
  // b2_maxTranslation = 2 cm per Step, so no disc can pass a wall; disc-disc
  // tunnelling needs v dt > D (> 5000 cm/s at dt = 1e-4). When on, TOI
  // sub-steps stop bodies early (time is lost) and their impulses are not in
  // the wall-force diagnostic.
  bool continuous = false;
  // Hysteresis of the wrap in x (cm): a disc is moved by -+Lx only once it is
  // h beyond the seam, so a small disc oscillating by +-0.18 cm with the tray
  // does not wrap back and forth (each wrap remakes its contacts).
  double wrap_hysteresis = 1.0;
  // Extra width of the ghost strip (cm), and the hysteresis of adding and
  // removing ghosts. Ghosts are updated once per model step, so a disc may
  // move up to this far between updates: margin > v_max dt (0.5 cm covers
  // 500 cm/s at dt = 1e-3).
  double ghost_margin = 0.5;
  // Keep every position in double precision beside Box2D's float one (bool):
  // x += h v in double plus Box2D's own position correction, and Box2D reset
  // to the nearest float when its float sum rounds away. Off, slow drifts
  // far from the tray centre are truncated by the float spacing (1.5e-5 cm
  // at 140 cm on the 320 cm tray: a big disc moving 0.3 cm/s at dt = 1e-4 s
  // loses ~1.4% of its displacement; below 0.08 cm/s it does not move).
  bool double_positions = true;
  // Thickness of the two wall boxes (cm): a disc that overlaps a wall by
  // less than half of it is pushed back inside.
  double wall_thickness = 10.0;
  // For `trayseg bench --box2d-glue` only, off otherwise (bool): each model
  // step is the tray's placement and the b2World::Step calls alone -- no
  // drag-and-noise update, no impulses read, no double-precision positions
  // (they are copied from Box2D's once per advance call), no wrap, no
  // ghosts -- so the physics is not the model's. The bench times it against
  // the full step from the same state: the cost of this backend's own work.
  // Not a scenario key and not in checkpoints.
  bool bare_steps = false;
};

// What the backend did so far (cumulative since construction).
struct Box2DStats {
  std::uint64_t steps = 0;            // model steps
  std::uint64_t world_steps = 0;      // b2World::Step calls
  std::uint64_t wraps = 0;            // SetTransform wraps across the seam
  std::uint64_t ghosts_created = 0;   // ghost fixtures added
  std::uint64_t ghosts_destroyed = 0; // ghost fixtures removed
  std::uint64_t ghosts = 0;           // ghost fixtures now
  std::uint64_t resyncs = 0;          // Box2D positions reset to the double-precision ones
  std::uint64_t clamped = 0;          // disc-steps at Box2D's speed limit (2 cm per Step)
  std::uint64_t contacts = 0;         // touching disc-disc contacts now (as of the last Step's collision pass)
  std::uint64_t seam_contacts = 0;    // of these, through a ghost fixture (pairs across the seam)
  std::uint64_t outside = 0;          // discs now outside the tray: centre beyond a wall, or not finite
  double step_seconds = 0;            // wall time inside b2World::Step (s)
  double own_seconds = 0;             // wall time of this backend's own work per step:
                                      // drag/noise, tray velocity, impulses, wrap, ghosts (s)
};

std::unique_ptr<Backend> make_box2d_backend(const Model& model, const DiscState& init,
                                            const Box2DOptions& options);

// Statistics of a backend made by make_box2d_backend; throws
// std::invalid_argument for any other backend.
Box2DStats box2d_stats(const Backend& backend);

}  // namespace trayseg
