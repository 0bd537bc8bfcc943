// The reference backend: the paper's spring-dashpot model (physics.md),
// integrated by a symmetric splitting with the exact drag-and-noise update
// (reference_backend.cpp has the scheme, the README the speed work).
#pragma once

#include "physics/backend.hpp"

#include <cstdint>
#include <memory>

namespace trayseg {

struct ReferenceOptions {
  int threads = 1;     // worker threads (threads; results do not depend on it)
  double skin = 0.15;  // neighbour-list skin (cm): a list is rebuilt once a disc has moved skin / 2
  // Discs per thread from which the contact forces run as one loop over all
  // list entries instead of a loop per disc (discs). The same bits either
  // way; the one loop has no loop exit per disc, which the branch predictor
  // learns on small trays only (docs/speed.md: at 993 discs the loop per
  // disc is 4% faster, from about 4000 the one loop, 52% at 99,251).
  std::size_t one_loop_from = 4000;
  // Steps per sweep (steps) and the discs per thread from which the step
  // runs in sweeps (discs). A sweep advances each thread's discs
  // sweep_steps steps in one pass over them, a wavefront in which a disc's
  // next step follows its neighbours' step while they are still in cache,
  // and the threads meet twice per sweep instead of once or twice per step.
  // The same bits as one step at a time: a sweep in which some disc moved
  // far enough to call for a list rebuild is done again step by step.
  // (docs/speed.md: a million discs x1.46-1.52 the cost per particle-step
  // of 993, against x2.18 without; at 993 and 99,251 discs, whose states
  // fit the 32 MB L3 of the machine measured, they gained nothing.)
  int sweep_steps = 8;
  std::size_t sweep_from = 200000;
};

// A reference backend's sweeps so far, and how many of them were done
// again step by step for a list rebuild (0 for any other backend).
struct SweepCounts {
  std::uint64_t sweeps = 0, replays = 0;  // (sweeps)
};
SweepCounts sweep_counts(const Backend& backend);

std::unique_ptr<Backend> make_reference_backend(const Model& model, const DiscState& init,
                                                const ReferenceOptions& options = {});

}  // namespace trayseg
