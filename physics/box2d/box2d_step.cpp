// One model step of the Box2D backend (box2d_world.hpp): the drag-and-noise
// update, the Box2D Steps, and what follows each Step and each model step.
#include "physics/box2d/box2d_world.hpp"

#include <algorithm>
#include <cmath>

namespace trayseg::box2d_detail {

void Box2DBackend::advance(std::uint64_t nsteps) {
  const double dt = m_.dt;
  const int S = opt_.substeps;
  const double hd = dt / S;   // the model's sub-step (s)
  const float h = float(hd);  // the same as Box2D sees it
  const std::size_t n = body_.size();
  if (opt_.bare_steps) {
    bare_advance(nsteps);
    return;
  }
  for (std::uint64_t s = 0; s < nsteps; ++s) {
    const Clock::time_point t0 = Clock::now();
    const std::uint64_t step = step_;
    // O: the exact drag-and-noise update over [t_n, t_n + dt].
    const TrayBath::StepCoefficients k = bath_.coefficients(step);
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed_[i]) continue;
      b2Body* b = body_[i];
      const b2Vec2 v = b->GetLinearVelocity();
      double vx = v.x, vy = v.y;
      bath_.apply(k, species_[i], std::uint32_t(i), step, vx, vy);
      b->SetLinearVelocity(b2Vec2(float(vx), float(vy)));
    }
    std::fill(step_ix_.begin(), step_ix_.end(), 0.0);
    std::fill(step_iy_.begin(), step_iy_.end(), 0.0);
    // S: contacts and drift, substeps Box2D steps.
    double in_step = 0;
    for (int sub = 0; sub < S; ++sub) {
      // The tray (cosmetic for frictionless walls, which push along y
      // only): placed at x_tray(t) and moved with v_tray at mid-step, so
      // its float position never drifts from the drive.
      const double t_start = (double(step) + double(sub) / S) * dt, t_mid = t_start + 0.5 * hd;
      tray_->SetTransform(b2Vec2(float(m_.drive.position(t_start)), 0.0f), 0.0f);
      tray_->SetLinearVelocity(b2Vec2(float(m_.drive.velocity(t_mid)), 0.0f));
      if (opt_.double_positions)
        for (std::size_t i = 0; i < n; ++i) p0_[i] = body_[i]->GetPosition();
      const Clock::time_point a = Clock::now();
      world_->Step(h, opt_.velocity_iterations, opt_.position_iterations);
      in_step += seconds(Clock::now() - a);
      ++world_steps_;
      collect_impulses();
      track_positions(h, hd);
    }
    for (std::size_t f = 0; f < fixed_list_.size(); ++f) {
      const std::size_t i = fixed_list_[f];
      last_ix_[i] = step_ix_[f];
      last_iy_[i] = step_iy_[f];
      fixed_ix_[i] += step_ix_[f];
      fixed_iy_[i] += step_iy_[f];
    }
    between_steps(h);
    ++step_;
    step_seconds_ += in_step;
    own_seconds_ += seconds(Clock::now() - t0) - in_step;
  }
}

// Box2DOptions::bare_steps: the tray and the Steps alone, timed as the
// full step times them; the positions are copied once at the end.
void Box2DBackend::bare_advance(std::uint64_t nsteps) {
  const double dt = m_.dt;
  const int S = opt_.substeps;
  const double hd = dt / S;
  const float h = float(hd);
  for (std::uint64_t s = 0; s < nsteps; ++s) {
    const Clock::time_point t0 = Clock::now();
    double in_step = 0;
    for (int sub = 0; sub < S; ++sub) {
      const double t_start = (double(step_) + double(sub) / S) * dt, t_mid = t_start + 0.5 * hd;
      tray_->SetTransform(b2Vec2(float(m_.drive.position(t_start)), 0.0f), 0.0f);
      tray_->SetLinearVelocity(b2Vec2(float(m_.drive.velocity(t_mid)), 0.0f));
      const Clock::time_point a = Clock::now();
      world_->Step(h, opt_.velocity_iterations, opt_.position_iterations);
      in_step += seconds(Clock::now() - a);
      ++world_steps_;
    }
    ++step_;
    step_seconds_ += in_step;
    own_seconds_ += seconds(Clock::now() - t0) - in_step;
  }
  for (std::size_t i = 0; i < body_.size(); ++i) {
    const b2Vec2 p = body_[i]->GetPosition();
    X_[i] = p.x;
    Y_[i] = p.y;
  }
}

// After each Step: the normal impulses (dyn s) of this Step on the walls
// and on the fixed discs, read from the solved manifolds.
void Box2DBackend::collect_impulses() {
  for (b2ContactEdge* e = tray_->GetContactList(); e; e = e->next) {
    const b2Contact* c = e->contact;
    if (!c->IsTouching()) continue;
    const b2Manifold* mf = c->GetManifold();
    double p = 0;
    for (int k = 0; k < mf->pointCount; ++k) p += mf->points[k].normalImpulse;
    const b2Fixture* wf = c->GetFixtureA()->GetBody() == tray_ ? c->GetFixtureA() : c->GetFixtureB();
    (wf == bottom_ ? imp_bottom_ : imp_top_) += p;
  }
  for (std::size_t f = 0; f < fixed_list_.size(); ++f) {
    const b2Body* b = body_[fixed_list_[f]];
    for (const b2ContactEdge* e = b->GetContactList(); e; e = e->next) {
      const b2Contact* c = e->contact;
      if (!c->IsTouching()) continue;
      const b2Manifold* mf = c->GetManifold();
      double p = 0;
      for (int k = 0; k < mf->pointCount; ++k) p += mf->points[k].normalImpulse;
      if (p == 0) continue;
      b2WorldManifold wm;
      c->GetWorldManifold(&wm);  // normal from A to B; the impulse pushes B along it
      const double sign = c->GetFixtureA()->GetBody() == b ? -1.0 : 1.0;
      step_ix_[f] += sign * p * wm.normal.x;
      step_iy_[f] += sign * p * wm.normal.y;
    }
  }
}

// After each Box2D Step: the double-precision positions. Box2D moves a
// body by c = fl(c0 + fl(h v)) and then corrects overlaps; X follows the
// same step in double, X += h v + (Box2D's correction), and Box2D is reset
// to the float nearest X whenever its own float sum has rounded away from
// it. Without this, float positions far from the origin truncate slow
// drifts (a step of less than half the float spacing, 0.5 * 1.5e-5 cm at
// |x_w| = 140 cm, is lost entirely).
void Box2DBackend::track_positions(float h, double hd) {
  const std::size_t n = body_.size();
  if (!opt_.double_positions) {
    for (std::size_t i = 0; i < n; ++i) {
      const b2Vec2 p = body_[i]->GetPosition();
      X_[i] = p.x;
      Y_[i] = p.y;
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed_[i]) continue;
    b2Body* b = body_[i];
    const b2Vec2 p = b->GetPosition(), v = b->GetLinearVelocity(), p0 = p0_[i];
    const float ux = p0.x + h * v.x, uy = p0.y + h * v.y;  // Box2D's unconstrained drift, in float
    X_[i] += hd * double(v.x) + (double(p.x) - double(ux));
    Y_[i] += hd * double(v.y) + (double(p.y) - double(uy));
    const float fx = float(X_[i]), fy = float(Y_[i]);
    if (fx != p.x || fy != p.y) {
      b->SetTransform(b2Vec2(fx, fy), 0.0f);
      ++resyncs_;
    }
  }
}

// Between model steps (the world is unlocked): wrap x with hysteresis,
// add and remove ghosts, count bodies at Box2D's speed limit.
void Box2DBackend::between_steps(float h) {
  const double vlim = 0.999 * double(b2_maxTranslation) / double(h);
  const double vlim2 = vlim * vlim;
  for (std::size_t i = 0; i < body_.size(); ++i) {
    if (fixed_[i]) continue;
    b2Body* b = body_[i];
    double& x = X_[i];
    if ((x >= wrap_hi_ || x < wrap_lo_) && std::isfinite(x)) {
      if (std::abs(x) > 4.0 * m_.Lx) x = std::fmod(x, m_.Lx);  // only a blown-up state moves this far
      while (x >= wrap_hi_) x -= m_.Lx;
      while (x < wrap_lo_) x += m_.Lx;
      b->SetTransform(b2Vec2(float(x), float(Y_[i])), 0.0f);
      ++wraps_;
    }
    if (!ghost_[i]) {
      if (x < ghost_on_) add_ghost(i);
    } else if (x > ghost_off_) {
      remove_ghost(i);
    }
    const b2Vec2 v = b->GetLinearVelocity();
    if (double(v.x) * v.x + double(v.y) * v.y >= vlim2) ++clamped_;
  }
}

}  // namespace trayseg::box2d_detail
