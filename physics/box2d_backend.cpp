// Placeholder until issue 3 lands: the Box2D backend is not written yet.
#include "box2d_backend.hpp"

#include <stdexcept>

namespace trayseg {

std::unique_ptr<Backend> make_box2d_backend(const Model&, const DiscState&, const Box2DOptions&) {
  throw std::runtime_error("the Box2D backend is not implemented yet");
}

}  // namespace trayseg
