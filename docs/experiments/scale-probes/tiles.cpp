// Throwaway probe (issue 20, 2026-12-21): ticks per disc-step of each phase
// of the reference step on (a) the stripes scene, (b) K copies of its state
// side by side along x (a K x 40 by 20 cm tray), (c) the same with the discs'
// numbers shuffled. The state is taken after WARM steps from the packing.
// Build and run from the repository root, after the main build:
//   g++ -O2 -std=c++20 -I. -Ibuild -o /tmp/tiles docs/experiments/scale-probes/tiles.cpp \
//       build/app/libtrayseg_app.a build/physics/libtrayseg_physics.a -lhwy -ltomlplusplus -lpthread
//   taskset -c 0 /tmp/tiles 16 33333
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/reference/reference_backend.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>
using namespace trayseg;

static void show(const char* label, const Model& m, const DiscState& s) {
  auto b = make_reference_backend(m, s, {});
  b->advance(20);
  const auto p0 = b->profile();
  b->advance(400);
  const auto p1 = b->profile();
  std::printf("%-16s %7zu discs:", label, s.size());
  for (std::size_t k = 0; k < p1.size(); ++k)
    std::printf("  %s %.1f", p1[k].phase.c_str(), (p1[k].ticks_per_step * 420 - p0[k].ticks_per_step * 20) / 400 / s.size());
  std::printf("\n");
}

static DiscState permuted(const DiscState& t, const std::vector<std::size_t>& perm) {
  DiscState u = t;
  for (std::size_t j = 0; j < t.size(); ++j) {
    const std::size_t k = perm[j];
    u.x[j] = t.x[k]; u.y[j] = t.y[k]; u.vx[j] = t.vx[k]; u.vy[j] = t.vy[k];
    u.diameter[j] = t.diameter[k]; u.species[j] = t.species[k]; u.fixed[j] = t.fixed[k];
  }
  return u;
}

int main(int argc, char** argv) {
  const int K = argc > 1 ? std::atoi(argv[1]) : 16;
  const long warm = argc > 2 ? std::atol(argv[2]) : 33333;
  const Scenario sc = load_scenario("scenarios/stripes.toml", {"run.dt=6e-6"});
  DiscState s = build_initial_state(sc);
  const Model m = sc.model();
  {
    auto b = make_reference_backend(m, s, {});
    b->advance(std::uint64_t(warm));
    b->read_state(s);
  }
  show("one tray", m, s);
  DiscState t;
  t.resize(s.size() * std::size_t(K));
  for (int r = 0; r < K; ++r)
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::size_t j = std::size_t(r) * s.size() + i;
      t.x[j] = s.x[i] + m.Lx * r; t.y[j] = s.y[i]; t.vx[j] = s.vx[i]; t.vy[j] = s.vy[i];
      t.diameter[j] = s.diameter[i]; t.species[j] = s.species[i]; t.fixed[j] = s.fixed[i];
    }
  Model mk = m;
  mk.Lx = m.Lx * K;
  show("copies", mk, t);
  std::vector<std::size_t> perm(t.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(1));
  show("copies shuffled", mk, permuted(t, perm));
}
