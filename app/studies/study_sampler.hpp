// What the studies (accuracy, stability, depletion, bench) attach to their
// Simulation: a sampler on a fixed grid of steps that hands each frame to a
// function, and the Simulation options of a study's own runs.
#pragma once

#include "app/driver/guard.hpp"
#include "app/driver/simulation.hpp"

#include <cstdint>
#include <functional>
#include <utility>

namespace trayseg {

// Samples at the steps first + k every (k >= 0, every >= 1) up to `last`
// (inclusive), and with `at_end` also at the target of every run_until,
// calling `f` with each frame; with `diagnostics`, the Simulation takes the
// backend's diagnostics at those steps.
class GridSampler final : public Observer {
 public:
  GridSampler(std::uint64_t first, std::uint64_t every, std::uint64_t last, bool diagnostics,
              std::function<void(const Frame&)> f, bool at_end = false)
      : first_(first), every_(every > 0 ? every : 1), last_(last), diagnostics_(diagnostics), at_end_(at_end),
        f_(std::move(f)) {}
  std::uint64_t next_sample(std::uint64_t step) const override {
    const std::uint64_t next = step < first_ ? first_ : first_ + ((step - first_) / every_ + 1) * every_;
    return next <= last_ ? next : kNever;
  }
  bool samples_at_end() const override { return at_end_; }
  bool wants_diagnostics() const override { return diagnostics_; }
  void sample(const Frame& frame) override {
    if (frame.first) return;  // Simulation::start: not a step of the grid
    if ((at_end_ && frame.last) || (frame.step >= first_ && frame.step <= last_ && (frame.step - first_) % every_ == 0))
      f_(frame);
  }

 private:
  std::uint64_t first_, every_, last_;
  bool diagnostics_, at_end_;
  std::function<void(const Frame&)> f_;
};

// A study's run: the guard of `trayseg run` with `limits`, checked every
// `guard_every` steps (0: the driver's default grid), no signals, no progress line.
inline SimulationOptions study_options(const GuardLimits& limits, std::uint64_t guard_every = 0) {
  SimulationOptions o;
  o.guard = limits;
  o.guard_every = guard_every;
  o.stop_on_signal = false;
  o.progress = false;
  return o;
}

}  // namespace trayseg
