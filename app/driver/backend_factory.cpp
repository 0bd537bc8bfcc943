#include "app/driver/backend_factory.hpp"

#include <stdexcept>
#include <thread>

namespace trayseg {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? int(hw) : 1;
}

BackendSpec backend_spec(const Scenario& s, int threads) {
  BackendSpec b;
  b.name = s.backend;
  b.reference.threads = resolve_threads(threads);
  b.reference.skin = s.skin;
  b.box2d = s.box2d;
  return b;
}

std::unique_ptr<Backend> make_backend(const BackendSpec& spec, const Model& model, const DiscState& init) {
  if (spec.name == "reference") return make_reference_backend(model, init, spec.reference);
  if (spec.name == "box2d") return make_box2d_backend(model, init, spec.box2d);
  throw std::invalid_argument("no such backend '" + spec.name + "' (reference or box2d)");
}

std::unique_ptr<Backend> make_backend(const Scenario& s, const DiscState& init, int threads) {
  if (s.backend != "reference" && s.backend != "box2d")
    throw ScenarioError(s.where() + ": key 'run.backend' = \"" + s.backend + "\": no such backend");
  try {
    return make_backend(backend_spec(s, threads), s.model(), init);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(s.where() + ": [" + s.backend + "]: " + e.what());
  }
}

}  // namespace trayseg
