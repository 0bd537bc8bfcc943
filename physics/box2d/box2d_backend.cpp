// The Box2D 2.4.1 backend: see box2d_backend.hpp for the design (splitting,
// units, seam, wrap). Box2D 2.4.1 is single threaded; the reference's threads option
// does not apply here.
#include "physics/box2d/box2d_world.hpp"

#include "physics/blob.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace trayseg {
namespace box2d_detail {

constexpr std::uint64_t kBlobTag = 0x3144324258534154ull;  // "TASXB2D1": Box2D state, layout 1

Box2DBackend::Box2DBackend(const Model& m, const DiscState& init, const Box2DOptions& o)
    : m_(m), opt_(o), bath_(m.bath()) {
  validate(init);
  const std::size_t n = init.size();
  dmax_ = 0;
  for (std::size_t i = 0; i < n; ++i) dmax_ = std::max(dmax_, init.diameter[i]);
  half_lx_ = 0.5 * m.Lx;
  half_ly_ = 0.5 * m.Ly;
  lxf_ = float(m.Lx);
  wrap_hi_ = half_lx_ + o.wrap_hysteresis;
  wrap_lo_ = -half_lx_ - o.wrap_hysteresis;
  ghost_on_ = -half_lx_ + o.wrap_hysteresis + dmax_ + o.ghost_margin;
  ghost_off_ = ghost_on_ + o.ghost_margin;
  // Right-wrapped discs (at -Lx/2 + h) must land inside the ghost strip and
  // left-wrapped ones (at Lx/2 - h) well outside it; this also gives
  // Lx > 2 D_max, so at most one periodic image of a pair can touch.
  if (!(m.Lx > 2.0 * (2.0 * o.wrap_hysteresis + dmax_ + 2.0 * o.ghost_margin)))
    throw std::invalid_argument("box2d backend: Lx = " + std::to_string(m.Lx) +
                                " cm is too short for wrap_hysteresis, ghost_margin and D_max");

  X_.resize(n); Y_.resize(n); p0_.resize(n);
  radius_.resize(n);
  species_ = init.species;
  fixed_ = init.fixed;
  fixed_ix_.assign(n, 0); fixed_iy_.assign(n, 0);
  last_ix_.assign(n, 0); last_iy_.assign(n, 0);
  std::vector<b2Vec2> pos(n), vel(n);
  std::vector<std::uint8_t> ghost(n);
  for (std::size_t i = 0; i < n; ++i) {
    radius_[i] = 0.5 * init.diameter[i];
    double x = std::fmod(init.x[i], m.Lx);
    if (x < 0) x += m.Lx;
    if (x >= m.Lx) x -= m.Lx;
    X_[i] = x - half_lx_;
    Y_[i] = init.y[i] - half_ly_;
    pos[i].Set(float(X_[i]), float(Y_[i]));
    if (fixed_[i]) vel[i].SetZero();
    else vel[i].Set(float(init.vx[i]), float(init.vy[i]));
    ghost[i] = X_[i] < ghost_on_ ? 1 : 0;
  }
  build_world(pos, vel, ghost);
}

void Box2DBackend::advance(std::uint64_t nsteps) {
  const double dt = m_.dt;
  const int S = opt_.substeps;
  const double hd = dt / S;   // the model's sub-step (s)
  const float h = float(hd);  // the same as Box2D sees it
  const std::size_t n = body_.size();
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

void Box2DBackend::read_state(DiscState& out) const {
  const std::size_t n = body_.size();
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const b2Vec2 v = body_[i]->GetLinearVelocity();
    double x = X_[i] + half_lx_;
    if (x < 0 || x >= m_.Lx) {
      x = std::fmod(x, m_.Lx);
      if (x < 0) x += m_.Lx;
      if (x >= m_.Lx) x -= m_.Lx;
    }
    out.x[i] = x;
    out.y[i] = Y_[i] + half_ly_;
    out.vx[i] = fixed_[i] ? 0.0 : double(v.x);
    out.vy[i] = fixed_[i] ? 0.0 : double(v.y);
    out.diameter[i] = 2.0 * radius_[i];
    out.species[i] = species_[i];
    out.fixed[i] = fixed_[i];
  }
}

void Box2DBackend::set_fixed(std::size_t i, bool f) {
  const std::uint8_t want = f ? 1 : 0;
  if (fixed_.at(i) == want) return;
  b2Body* b = body_[i];
  if (f) {
    b->SetType(b2_staticBody);  // zero velocity, infinite mass, contacts remade
  } else {
    b->SetType(b2_dynamicBody);
    set_mass(i);
    b->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  }
  fixed_[i] = want;
  fixed_ix_[i] = fixed_iy_[i] = last_ix_[i] = last_iy_[i] = 0;
  rebuild_fixed_list();
}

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
// contacts continue bit-identically (tests/test_checkpoint.cpp measures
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

void Box2DBackend::validate(const DiscState& init) const {
  const std::size_t n = init.size();
  if (init.y.size() != n || init.vx.size() != n || init.vy.size() != n ||
      init.diameter.size() != n || init.species.size() != n || init.fixed.size() != n)
    throw std::invalid_argument("box2d backend: DiscState arrays differ in length");
  if (n > 0xffffffffu) throw std::invalid_argument("box2d backend: too many discs");
  if (!(m_.dt > 0) || !(m_.Lx > 0) || !(m_.Ly > 0))
    throw std::invalid_argument("box2d backend: dt, Lx and Ly must be positive");
  if (!(m_.restitution >= 0 && m_.restitution <= 1))
    throw std::invalid_argument("box2d backend: restitution must be in [0, 1]");
  if (opt_.velocity_iterations < 1 || opt_.position_iterations < 0 || opt_.substeps < 1)
    throw std::invalid_argument(
        "box2d backend: velocity_iterations >= 1, position_iterations >= 0, substeps >= 1");
  if (!(opt_.wrap_hysteresis >= 0) || !(opt_.ghost_margin > 0) || !(opt_.wall_thickness > 0))
    throw std::invalid_argument(
        "box2d backend: wrap_hysteresis >= 0, ghost_margin > 0 and wall_thickness > 0 (cm)");
  for (std::size_t i = 0; i < n; ++i) {
    if (init.species[i] >= kSpeciesCount) throw std::invalid_argument("box2d backend: bad species");
    if (!(init.diameter[i] > 0)) throw std::invalid_argument("box2d backend: diameters must be positive");
  }
}


b2FixtureDef Box2DBackend::disc_fixture(const b2Shape* shape, std::size_t i) const {
  b2FixtureDef fd;
  fd.shape = shape;
  const double r = radius_[i];
  fd.density = float(m_.species[species_[i]].mass / (kPi * r * r));
  fd.friction = 0.0f;
  fd.restitution = float(m_.restitution);
  fd.restitutionThreshold = 0.0f;  // the default 1 cm/s would make slow impacts stick
  return fd;
}

// The kinematic tray: two wall boxes whose inner faces, with Box2D's
// polygon skin b2_polygonRadius, lie at y = 0 and y = Ly.
void Box2DBackend::make_tray(double dmax, double t) {
  b2BodyDef td;
  td.type = b2_kinematicBody;
  td.position.Set(float(m_.drive.position(t)), 0.0f);
  td.fixedRotation = true;
  td.allowSleep = false;
  tray_ = world_->CreateBody(&td);
  // Long enough for every primary, wherever the tray is: |x_w| <= Lx/2 + h + D.
  const double W = half_lx_ + opt_.wrap_hysteresis + std::abs(m_.drive.amplitude) + 2.0 * dmax + 1.0;
  const double T = opt_.wall_thickness, skin = b2_polygonRadius;
  auto wall = [&](double face, double back) {
    b2Vec2 v[4];
    v[0].Set(float(-W), float(face));
    v[1].Set(float(W), float(face));
    v[2].Set(float(W), float(back));
    v[3].Set(float(-W), float(back));
    b2PolygonShape box;
    box.Set(v, 4);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.density = 0.0f;
    fd.friction = 0.0f;
    fd.restitution = float(m_.restitution);
    fd.restitutionThreshold = 0.0f;
    fd.filter.categoryBits = kWall;
    fd.filter.maskBits = kPrimary;
    return tray_->CreateFixture(&fd);
  };
  bottom_ = wall(-half_ly_ - skin, -half_ly_ - skin - T);
  top_ = wall(half_ly_ + skin, half_ly_ + skin + T);
}

// A new world holding the tray and the discs in index order (body, then
// its ghost), as the constructor makes it: at positions `pos` (world
// coordinates, float), velocities `vel`, fixed_ and a ghost where ghost[i].
void Box2DBackend::build_world(const std::vector<b2Vec2>& pos, const std::vector<b2Vec2>& vel,
                 const std::vector<std::uint8_t>& ghost) {
  const std::size_t n = pos.size();
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  world_->SetAllowSleeping(false);
  world_->SetWarmStarting(opt_.warm_starting);
  world_->SetContinuousPhysics(opt_.continuous);
  world_->SetSubStepping(false);
  make_tray(dmax_, double(step_) * m_.dt);
  body_.assign(n, nullptr);
  ghost_.assign(n, nullptr);
  for (std::size_t i = 0; i < n; ++i) {
    b2BodyDef bd;
    bd.type = fixed_[i] ? b2_staticBody : b2_dynamicBody;
    bd.position = pos[i];
    if (!fixed_[i]) bd.linearVelocity = vel[i];
    bd.fixedRotation = true;  // a ghost's impulse has lever arm Lx
    bd.allowSleep = false;
    bd.bullet = false;
    bd.userData.pointer = i;
    b2Body* b = world_->CreateBody(&bd);
    body_[i] = b;
    b2CircleShape c;
    c.m_radius = float(radius_[i]);
    b2FixtureDef fd = disc_fixture(&c, i);
    fd.filter.categoryBits = kPrimary;
    fd.filter.maskBits = kPrimary | kGhost | kWall;
    b->CreateFixture(&fd);
    set_mass(i);
    if (ghost[i]) add_ghost(i);
  }
  rebuild_fixed_list();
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

void Box2DBackend::set_mass(std::size_t i) {
  b2Body* b = body_[i];
  if (b->GetType() != b2_dynamicBody) return;
  b2MassData md;
  md.mass = float(m_.species[species_[i]].mass);
  md.center.SetZero();
  md.I = 0.0f;
  b->SetMassData(&md);
}

void Box2DBackend::add_ghost(std::size_t i) {
  b2CircleShape c;
  c.m_radius = float(radius_[i]);
  c.m_p.Set(lxf_, 0.0f);
  b2FixtureDef fd = disc_fixture(&c, i);
  fd.density = 0.0f;  // the body's mass stays that of the primary
  fd.filter.categoryBits = kGhost;
  fd.filter.maskBits = kPrimary;
  ghost_[i] = body_[i]->CreateFixture(&fd);
  ++ghosts_created_;
}

void Box2DBackend::remove_ghost(std::size_t i) {
  body_[i]->DestroyFixture(ghost_[i]);  // resets the mass data from the densities
  ghost_[i] = nullptr;
  set_mass(i);
  ++ghosts_destroyed_;
}

void Box2DBackend::rebuild_fixed_list() {
  fixed_list_.clear();
  for (std::size_t i = 0; i < fixed_.size(); ++i)
    if (fixed_[i]) fixed_list_.push_back(i);
  step_ix_.assign(fixed_list_.size(), 0);
  step_iy_.assign(fixed_list_.size(), 0);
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

}  // namespace box2d_detail

std::unique_ptr<Backend> make_box2d_backend(const Model& model, const DiscState& init,
                                            const Box2DOptions& options) {
  return std::make_unique<box2d_detail::Box2DBackend>(model, init, options);
}

Box2DStats box2d_stats(const Backend& backend) {
  const auto* b = dynamic_cast<const box2d_detail::Box2DBackend*>(&backend);
  if (!b) throw std::invalid_argument("box2d_stats: not a Box2D backend (" + backend.name() + ")");
  return b->stats();
}

}  // namespace trayseg
