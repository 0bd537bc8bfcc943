// The one place backends are made: every command and study names what it
// wants in a BackendSpec (from a scenario, or built by hand for the
// isolated cases of the accuracy report) and gets it from make_backend.
#pragma once

#include "app/io/scenario.hpp"
#include "physics/backend.hpp"
#include "physics/box2d/box2d_backend.hpp"
#include "physics/reference/reference_backend.hpp"

#include <memory>
#include <string>

namespace trayseg {

struct BackendSpec {
  std::string name = "reference";  // "reference" or "box2d" (Backend::name())
  ReferenceOptions reference;      // threads, skin (reference backend)
  Box2DOptions box2d;              // iterations, sub-steps, seam, walls (Box2D backend)
};

// The backend a scenario selects, its settings and `threads` worker threads
// (threads; 0 = all cores; the reference uses them, Box2D steps on one).
BackendSpec backend_spec(const Scenario& s, int threads);

// Throws std::invalid_argument for an unknown name or settings a backend refuses.
std::unique_ptr<Backend> make_backend(const BackendSpec& spec, const Model& model, const DiscState& init);

// make_backend(backend_spec(s, threads), s.model(), init); a refusal is a
// ScenarioError naming the scenario.
std::unique_ptr<Backend> make_backend(const Scenario& s, const DiscState& init, int threads);

// `requested` worker threads, or all cores for 0 (threads).
int resolve_threads(int requested);

}  // namespace trayseg
