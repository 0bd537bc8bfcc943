// One interface for every physics backend: create from a Model and an
// initial state, advance, read the state, hold discs fixed.
#pragma once

#include "physics/model/model.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace trayseg {

// Quantities a backend accumulates between two calls of take_diagnostics().
struct Diagnostics {
  double elapsed = 0;        // simulated time covered (s)
  double wall_force_bottom = 0;  // time-averaged normal force on the wall y = 0 (dyn)
  double wall_force_top = 0;     // same on y = Ly (dyn)
  double max_overlap = 0;    // largest overlap / min(D_i, D_j) now (1); walls count with D_i
  std::vector<double> fixed_force_x, fixed_force_y;  // time-averaged force on each fixed disc (dyn), in disc order of fixed_index
  std::vector<std::uint32_t> fixed_index;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Advance by n time steps of Model::dt.
  virtual void advance(std::uint64_t n) = 0;
  virtual std::uint64_t step_count() const = 0;
  // Positions (x wrapped into [0, Lx)) and velocities at the current step.
  virtual void read_state(DiscState& out) const = 0;
  // Hold disc i in place (velocity zero) or release it.
  virtual void set_fixed(std::size_t i, bool fixed) = 0;
  virtual Diagnostics take_diagnostics() = 0;
  // Largest overlap / min(D_i, D_j) now (1), walls counting with D_i; the
  // same number take_diagnostics() reports, without ending its interval.
  virtual double max_overlap() const = 0;
  virtual const Model& model() const = 0;

  // Checkpoints: the backend's whole dynamic state (step, positions,
  // velocities, forces, accumulators, anything the next step reads) as bytes,
  // and back into a backend created from the same Model and initial state.
  // What a restored backend reproduces is stated by each backend; the
  // reference continues bit-identically. restore() throws
  // std::runtime_error on a blob that does not fit.
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void restore(const std::vector<std::uint8_t>& blob) = 0;

  // Where the steps' time went, phase by phase, over every advance() since
  // the backend was made: ticks per step (the reference reads them with
  // read_ticks(): the time-stamp counter on x86, steady_clock elsewhere), averaged over
  // the worker threads (a tick is a fixed fraction of a second, not a core
  // cycle). Empty for a backend that does not time its phases.
  struct PhaseTime {
    std::string phase;
    double ticks_per_step = 0;  // (1)
    // Quantiles of one step's time in the phase, where the backend records
    // them (ticks, within 12.5%; all 0 if not): a mean made of rare long
    // steps has a small median.
    double median = 0, p90 = 0, p99 = 0;
  };
  virtual std::vector<PhaseTime> profile() const { return {}; }
  // Worker threads the backend steps with (1 for Box2D; the reference uses
  // at most one per 64 discs). (threads)
  virtual int threads() const { return 1; }

  double time() const { return double(step_count()) * model().dt; }
};

}  // namespace trayseg
