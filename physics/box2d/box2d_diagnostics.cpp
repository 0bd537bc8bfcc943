// What the Box2D backend reports besides the state (box2d_world.hpp): the
// diagnostics interval, the largest overlap, and Box2DStats.
#include "physics/box2d/box2d_world.hpp"

#include <algorithm>
#include <cmath>

namespace trayseg::box2d_detail {

Diagnostics Box2DBackend::take_diagnostics() {
  Diagnostics d;
  d.elapsed = double(step_ - diag_step_) * m_.dt;
  for (std::size_t i = 0; i < body_.size(); ++i) {
    if (fixed_[i]) {
      d.fixed_index.push_back(std::uint32_t(i));
      // Without elapsed time: the impulse of the last step over dt, the
      // nearest thing to an instantaneous force in an impulse solver.
      d.fixed_force_x.push_back(d.elapsed > 0 ? fixed_ix_[i] / d.elapsed : last_ix_[i] / m_.dt);
      d.fixed_force_y.push_back(d.elapsed > 0 ? fixed_iy_[i] / d.elapsed : last_iy_[i] / m_.dt);
    }
    fixed_ix_[i] = fixed_iy_[i] = 0;
  }
  if (d.elapsed > 0) {
    d.wall_force_bottom = imp_bottom_ / d.elapsed;
    d.wall_force_top = imp_top_ / d.elapsed;
  }
  imp_bottom_ = imp_top_ = 0;
  d.max_overlap = max_overlap();
  diag_step_ = step_;
  return d;
}

struct Box2DBackend::OverlapQuery final : b2QueryCallback {
  const Box2DBackend* self = nullptr;
  std::size_t i = 0;
  double xi = 0, yi = 0, ri = 0, worst = 0;
  bool ReportFixture(b2Fixture* f) override {
    const std::uint16_t cat = f->GetFilterData().categoryBits;
    if (cat == kWall) return true;
    b2Body* b = f->GetBody();
    const std::size_t j = std::size_t(b->GetUserData().pointer);
    if (j == i) return true;
    const double xj = self->X_[j] + (cat == kGhost ? double(self->lxf_) : 0.0);
    const double dx = xi - xj, dy = yi - self->Y_[j], rj = self->radius_[j];
    const double d = ri + rj - std::sqrt(dx * dx + dy * dy);
    if (d > 0) worst = std::max(worst, d / (2.0 * std::min(ri, rj)));
    return true;
  }
};

// Largest overlap / min(D_i, D_j) now, walls with D_i: from the broadphase
// (which already knows wraps and new ghosts), not from the contact list.
double Box2DBackend::max_overlap() const {
  OverlapQuery q;
  q.self = this;
  for (std::size_t i = 0; i < body_.size(); ++i) {
    const b2Vec2 p = body_[i]->GetPosition();
    q.i = i;
    q.xi = X_[i];
    q.yi = Y_[i];
    q.ri = radius_[i];
    const float r = float(radius_[i]);
    b2AABB box;
    box.lowerBound.Set(p.x - r, p.y - r);
    box.upperBound.Set(p.x + r, p.y + r);
    world_->QueryAABB(&q, box);
    const double ri = radius_[i], y = Y_[i] + half_ly_;
    q.worst = std::max(q.worst, (ri - y) / (2.0 * ri));
    q.worst = std::max(q.worst, (y + ri - m_.Ly) / (2.0 * ri));
  }
  return q.worst;
}

Box2DStats Box2DBackend::stats() const {
  Box2DStats s;
  s.steps = step_;
  s.world_steps = world_steps_;
  s.wraps = wraps_;
  s.ghosts_created = ghosts_created_;
  s.ghosts_destroyed = ghosts_destroyed_;
  s.ghosts = ghosts_created_ - ghosts_destroyed_;
  s.clamped = clamped_;
  for (std::size_t i = 0; i < body_.size(); ++i)
    if (!std::isfinite(X_[i]) || !std::isfinite(Y_[i]) || std::abs(Y_[i]) > half_ly_) ++s.outside;
  s.resyncs = resyncs_;
  for (const b2Contact* c = world_->GetContactList(); c; c = c->GetNext()) {
    if (!c->IsTouching()) continue;
    const std::uint16_t a = c->GetFixtureA()->GetFilterData().categoryBits;
    const std::uint16_t b = c->GetFixtureB()->GetFilterData().categoryBits;
    if (a == kWall || b == kWall) continue;
    ++s.contacts;
    if (a == kGhost || b == kGhost) ++s.seam_contacts;
  }
  s.step_seconds = step_seconds_;
  s.own_seconds = own_seconds_;
  return s;
}

}  // namespace trayseg::box2d_detail
