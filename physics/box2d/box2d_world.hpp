// Internal to physics/box2d: the Box2D backend's class, shared by its source
// files; nothing outside physics/box2d includes it (the public interface is
// box2d_backend.hpp, which also has the design: splitting, units, seam, wrap).
//   box2d_backend.cpp     construction, the Box2D world and its bodies, the
//                         fixed flags, read_state, the factory
//   box2d_step.cpp        advance: one model step and what follows each Step
//   box2d_checkpoint.cpp  save / restore
//   box2d_diagnostics.cpp take_diagnostics, max_overlap, stats
#pragma once

#include "physics/box2d/box2d_backend.hpp"

#include <box2d/box2d.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace trayseg {

class BlobReader;
class BlobWriter;

namespace box2d_detail {

// Collision categories: primaries meet everything, ghosts and walls meet
// primaries only.
constexpr std::uint16_t kPrimary = 0x0001, kGhost = 0x0002, kWall = 0x0004;

using Clock = std::chrono::steady_clock;
inline double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

class Box2DBackend final : public Backend {
 public:
  Box2DBackend(const Model& m, const DiscState& init, const Box2DOptions& o);

  std::string name() const override { return "box2d"; }
  std::uint64_t step_count() const override { return step_; }
  const Model& model() const override { return m_; }

  void advance(std::uint64_t nsteps) override;
  void read_state(DiscState& out) const override;
  void set_fixed(std::size_t i, bool f) override;
  std::vector<std::uint8_t> save() const override;
  void restore(const std::vector<std::uint8_t>& blob) override;
  Diagnostics take_diagnostics() override;
  double max_overlap() const override;
  Box2DStats stats() const;

 private:
  struct OverlapQuery;

  // Construction and the world (box2d_backend.cpp).
  void validate(const DiscState& init) const;
  void build_world(const std::vector<b2Vec2>& pos, const std::vector<b2Vec2>& vel,
                   const std::vector<std::uint8_t>& ghost);
  void make_tray(double dmax, double t);
  b2FixtureDef disc_fixture(const b2Shape* shape, std::size_t i) const;
  void set_mass(std::size_t i);
  void add_ghost(std::size_t i);
  void remove_ghost(std::size_t i);
  void rebuild_fixed_list();
  // Within a model step (box2d_step.cpp).
  void collect_impulses();
  void track_positions(float h, double hd);
  void between_steps(float h);
  void bare_advance(std::uint64_t nsteps);
  // Checkpoints (box2d_checkpoint.cpp).
  void put_settings(BlobWriter& w) const;
  void check_settings(BlobReader& r) const;

  Model m_;
  Box2DOptions opt_;
  TrayBath bath_;
  std::unique_ptr<b2World> world_;
  b2Body* tray_ = nullptr;
  const b2Fixture* bottom_ = nullptr;
  const b2Fixture* top_ = nullptr;
  std::vector<b2Body*> body_;
  std::vector<b2Fixture*> ghost_;   // the ghost fixture of each disc, or null
  std::vector<double> radius_;      // (cm)
  std::vector<double> X_, Y_;       // positions in world coordinates, double precision (cm)
  std::vector<b2Vec2> p0_;          // Box2D's float positions before the current Step (cm)
  std::vector<std::uint8_t> species_, fixed_;
  std::vector<std::size_t> fixed_list_;
  std::vector<double> fixed_ix_, fixed_iy_;  // impulse on each fixed disc since the last diagnostics (dyn s)
  std::vector<double> last_ix_, last_iy_;    // same over the last model step (dyn s)
  std::vector<double> step_ix_, step_iy_;    // same during the current step, per fixed_list_ entry (dyn s)
  double imp_bottom_ = 0, imp_top_ = 0;      // normal impulse on the walls since the last diagnostics (dyn s)
  double half_lx_ = 0, half_ly_ = 0;         // world origin = tray centre (cm)
  double dmax_ = 0;                          // largest diameter (cm)
  float lxf_ = 0;                            // Lx as Box2D stores it (cm)
  double wrap_hi_ = 0, wrap_lo_ = 0;         // wrap thresholds in x_w (cm)
  double ghost_on_ = 0, ghost_off_ = 0;      // ghost strip edges in x_w (cm)
  std::uint64_t step_ = 0, diag_step_ = 0, world_steps_ = 0;
  std::uint64_t resyncs_ = 0, wraps_ = 0, ghosts_created_ = 0, ghosts_destroyed_ = 0, clamped_ = 0;
  double step_seconds_ = 0, own_seconds_ = 0;
};

}  // namespace box2d_detail
}  // namespace trayseg
