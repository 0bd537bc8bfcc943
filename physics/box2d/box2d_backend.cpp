// The Box2D 2.4.1 backend: construction, the Box2D world and its bodies, the
// fixed flags, read_state, and the factory. See box2d_backend.hpp for the
// design (splitting, units, seam, wrap) and box2d_world.hpp for the other
// files. Box2D 2.4.1 is single threaded; the reference's threads option
// does not apply here.
#include "physics/box2d/box2d_world.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace trayseg {
namespace box2d_detail {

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
