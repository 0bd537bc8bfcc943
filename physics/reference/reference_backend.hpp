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
};

std::unique_ptr<Backend> make_reference_backend(const Model& model, const DiscState& init,
                                                const ReferenceOptions& options = {});

}  // namespace trayseg
