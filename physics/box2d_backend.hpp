// The Box2D 2.4.1 backend (issue 3): discs as Box2D bodies on a kinematic tray.
#pragma once

#include "backend.hpp"

namespace trayseg {

// Settings of this backend; every tunable with its unit.
struct Box2DOptions {
  int velocity_iterations = 8;  // solver velocity iterations per Step (1)
  int position_iterations = 3;  // solver position iterations per Step (1)
};

std::unique_ptr<Backend> make_box2d_backend(const Model& model, const DiscState& init,
                                            const Box2DOptions& options);

}  // namespace trayseg
