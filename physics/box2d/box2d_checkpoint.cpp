// Checkpoints of the Box2D backend: save and restore (box2d_world.hpp).
#include "physics/box2d/box2d_world.hpp"

#include "physics/blob.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace trayseg::box2d_detail {
namespace {

constexpr std::uint64_t kBlobTag = 0x3144324258534154ull;  // "TASXB2D1": Box2D state, layout 1

}  // namespace

// Checkpoints. Restored exactly: the step (hence the tray phase and the
// noise keys), Box2D's float positions and velocities, the double-precision
// positions, fixed flags, which discs carry a ghost fixture, the impulse
// accumulators of the walls and fixed discs, and the counters of stats().
// Not restorable (Box2D 2.4.1 has no snapshot API): the contact list and
// its manifolds (the warm-start impulses, used only with warm_starting),
// the broadphase tree (fat AABBs, proxy ids) and the island order. restore()
// builds a new world from the saved bodies, in the order of construction,
// so it does not depend on the history of the backend it is called on; the
// contacts are found afresh at the next Step. What differs afterwards is
// the order in which the iterative solver visits touching contacts, which
// changes the rounding of a disc with several contacts at once (a dense
// state), so the trajectory then departs from the uninterrupted one by
// float rounding, amplified by the chaos of the dynamics; discs without
// contacts continue bit-identically (tests/physics/box2d/test_box2d_checkpoint.cpp measures
// both; box2d_backend.hpp has the numbers).
std::vector<std::uint8_t> Box2DBackend::save() const {
  const std::size_t n = body_.size();
  BlobWriter w;
  w.put(kBlobTag);
  w.put(std::uint64_t(n));
  put_settings(w);
  w.put(step_); w.put(diag_step_); w.put(world_steps_);
  w.put(resyncs_); w.put(wraps_); w.put(ghosts_created_); w.put(ghosts_destroyed_); w.put(clamped_);
  w.put(step_seconds_); w.put(own_seconds_);
  w.put(imp_bottom_); w.put(imp_top_);
  w.put(radius_); w.put(species_); w.put(fixed_);
  w.put(X_); w.put(Y_);
  std::vector<float> px(n), py(n), vx(n), vy(n);
  std::vector<std::uint8_t> ghost(n);
  for (std::size_t i = 0; i < n; ++i) {
    const b2Vec2 p = body_[i]->GetPosition(), v = body_[i]->GetLinearVelocity();
    px[i] = p.x; py[i] = p.y; vx[i] = v.x; vy[i] = v.y;
    ghost[i] = ghost_[i] ? 1 : 0;
  }
  w.put(px); w.put(py); w.put(vx); w.put(vy); w.put(ghost);
  w.put(fixed_ix_); w.put(fixed_iy_); w.put(last_ix_); w.put(last_iy_);
  return w.take();
}

// All or nothing: a blob that does not fit leaves the backend as it was.
void Box2DBackend::restore(const std::vector<std::uint8_t>& blob) {
  const std::size_t n = body_.size();
  BlobReader r(blob);
  std::uint64_t tag = 0, count = 0;
  r.get(tag);
  if (tag != kBlobTag) throw std::runtime_error("checkpoint blob: not a Box2D backend state");
  r.get(count);
  if (count != n)
    throw std::runtime_error("checkpoint blob: holds " + std::to_string(count) + " discs, this backend has " +
                             std::to_string(n));
  check_settings(r);
  std::uint64_t step = 0, diag_step = 0, world_steps = 0, resyncs = 0, wraps = 0, created = 0, destroyed = 0,
                clamped = 0;
  double step_seconds = 0, own_seconds = 0, imp_bottom = 0, imp_top = 0;
  r.get(step); r.get(diag_step); r.get(world_steps);
  r.get(resyncs); r.get(wraps); r.get(created); r.get(destroyed); r.get(clamped);
  r.get(step_seconds); r.get(own_seconds);
  r.get(imp_bottom); r.get(imp_top);
  std::vector<double> radius, X, Y;
  std::vector<std::uint8_t> species, fixed, ghost;
  r.get_sized(radius, n); r.get_sized(species, n); r.get_sized(fixed, n);
  if (radius != radius_ || species != species_)
    throw std::runtime_error("checkpoint blob: the discs' diameters or species differ from this backend's");
  r.get_sized(X, n); r.get_sized(Y, n);
  std::vector<float> px, py, vx, vy;
  r.get_sized(px, n); r.get_sized(py, n); r.get_sized(vx, n); r.get_sized(vy, n);
  r.get_sized(ghost, n);
  std::vector<double> fix_ix, fix_iy, last_ix, last_iy;
  r.get_sized(fix_ix, n); r.get_sized(fix_iy, n); r.get_sized(last_ix, n); r.get_sized(last_iy, n);
  r.expect_end();
  if (diag_step > step || destroyed > created) throw std::runtime_error("checkpoint blob: inconsistent counters");
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed[i] > 1 || ghost[i] > 1) throw std::runtime_error("checkpoint blob: a flag is neither 0 nor 1");
    // save() only ever sees states that passed the run's guard; anything
    // else would reach Box2D's broadphase as NaN bounds.
    if (!std::isfinite(X[i] + Y[i] + double(px[i]) + double(py[i]) + double(vx[i]) + double(vy[i])) ||
        std::abs(X[i]) > 4.0 * m_.Lx || std::abs(Y[i]) > m_.Ly)
      throw std::runtime_error("checkpoint blob: disc " + std::to_string(i) +
                               " has a position or velocity that is not finite or far outside the tray");
  }

  std::vector<b2Vec2> pos(n), vel(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[i].Set(px[i], py[i]);
    vel[i].Set(vx[i], vy[i]);
  }
  fixed_.swap(fixed);
  X_.swap(X); Y_.swap(Y);
  fixed_ix_.swap(fix_ix); fixed_iy_.swap(fix_iy);
  last_ix_.swap(last_ix); last_iy_.swap(last_iy);
  step_ = step; diag_step_ = diag_step;
  build_world(pos, vel, ghost);
  world_steps_ = world_steps; resyncs_ = resyncs; wraps_ = wraps;
  ghosts_created_ = created; ghosts_destroyed_ = destroyed; clamped_ = clamped;
  step_seconds_ = step_seconds; own_seconds_ = own_seconds;
  imp_bottom_ = imp_bottom; imp_top_ = imp_top;
}

// The settings a continuation depends on, written into and checked against a blob.
void Box2DBackend::put_settings(BlobWriter& w) const {
  w.put(m_.dt); w.put(m_.Lx); w.put(m_.Ly);
  w.put(std::int32_t(opt_.substeps)); w.put(std::int32_t(opt_.velocity_iterations));
  w.put(std::int32_t(opt_.position_iterations));
  w.put(std::uint8_t(opt_.warm_starting)); w.put(std::uint8_t(opt_.continuous));
  w.put(std::uint8_t(opt_.double_positions));
  w.put(opt_.wrap_hysteresis); w.put(opt_.ghost_margin); w.put(opt_.wall_thickness);
}

void Box2DBackend::check_settings(BlobReader& r) const {
  BlobWriter mine;
  put_settings(mine);
  const std::vector<std::uint8_t> want = mine.take();
  std::vector<std::uint8_t> got(want.size());
  for (auto& b : got) r.get(b);
  if (got != want)
    throw std::runtime_error("checkpoint blob: written with other Box2D settings (dt, tray, substeps, "
                             "iterations, warm_starting, continuous, double_positions, wrap, ghost or wall)");
}

}  // namespace trayseg::box2d_detail
