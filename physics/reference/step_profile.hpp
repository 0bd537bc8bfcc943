// Where a thread's steps go, phase by phase: a struct with one counter per
// phase, filled as the step runs (the manner of Box2D's b2Profile, which
// b2World_Step fills phase by phase), by a stopwatch that adds the time
// since its last stamp to the phase just done (LAMMPS's timer->stamp() in
// Verlet::run). Ticks are read_ticks() ticks (threads.hpp).
#pragma once

#include "physics/backend.hpp"
#include "physics/reference/threads.hpp"
#include "physics/reference/tick_histogram.hpp"

#include <cstdint>
#include <vector>

namespace trayseg {

// One thread's ticks in each phase of its steps, summed since the backend was made.
struct StepProfile {
  std::uint64_t first_half = 0;    // B A O A of its discs, and its arrival at the step barrier
  std::uint64_t inner_forces = 0;  // forces on its inner discs, before waiting for the others
  std::uint64_t wait = 0;          // at the step barriers (and a block's last one), rebuilds excluded
  TickHistogram wait_steps;        // one step's wait, step by step
  std::uint64_t rebuild = 0;       // re-splitting and rebuilding the list (thread 0 alone; the others wait)
  std::uint64_t outer_forces = 0;  // forces on its other discs (on all of them after a rebuild)
  std::uint64_t impulses = 0;      // adding the step's wall and held-disc forces to the impulses
  std::uint64_t final_kick = 0;    // the last B of each block
  std::uint64_t sweeps = 0;        // sweeps of several steps (first halves, forces, impulses; reference_sweep.cpp)

  // Its work, as rebalance() weighs the threads' speeds.
  std::uint64_t working() const { return first_half + inner_forces + outer_forces + impulses + sweeps; }
  StepProfile& operator+=(const StepProfile& o);
};

// The profile as Backend::profile() reports it, from the sum of the threads'
// StepProfiles over `steps` steps on `threads` threads: ticks per step and
// thread, except the rebuilds, which one thread does while the others wait,
// so that the phases add up to a step. Empty before the first step.
std::vector<Backend::PhaseTime> phase_times(const StepProfile& sum, int threads, std::uint64_t steps);

// Adds the ticks since its last stamp (or since it was made) to a phase.
class Stopwatch {
 public:
  Stopwatch() : last_(read_ticks()) {}
  void stamp(std::uint64_t& phase) { phase += lap(); }
  // The ticks since the last stamp or lap; starts the next interval.
  std::uint64_t lap() {
    const std::uint64_t now = read_ticks();
    const std::uint64_t d = now - last_;
    last_ = now;
    return d;
  }

 private:
  std::uint64_t last_;
};

}  // namespace trayseg
