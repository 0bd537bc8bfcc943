// The reference backend: the paper's spring-dashpot model (physics.md),
// integrated by a symmetric splitting with the exact drag-and-noise update
// (reference_backend.cpp has the scheme, the README the speed work).
#pragma once

#include "physics/backend.hpp"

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
};

std::unique_ptr<Backend> make_reference_backend(const Model& model, const DiscState& init,
                                                const ReferenceOptions& options = {});

}  // namespace trayseg
