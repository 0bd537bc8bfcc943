// Throwaway probe (issue 20, 2026-12-21): ticks per disc-step of each phase
// of the reference step on the stripes scene packed on a tray F times the
// area (sides x sqrt(F), or with a third argument Lx x F at the same Ly),
// measured over about 4e8 particle-steps after WARM steps; then the
// contacts per disc and the pairs within the list's reach (0.15 cm skin).
// Build and run from the repository root, after the main build:
//   g++ -O2 -std=c++20 -I. -Ibuild -o /tmp/packed docs/experiments/scale-probes/packed.cpp \
//       build/app/libtrayseg_app.a build/physics/libtrayseg_physics.a -lhwy -ltomlplusplus -lpthread
//   for f in 1 16 100; do taskset -c 0 /tmp/packed $f 33333; done; taskset -c 0 /tmp/packed 16 33333 long
#include "app/io/scenario.hpp"
#include "app/setup/initial_state.hpp"
#include "physics/reference/reference_backend.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
using namespace trayseg;

int main(int argc, char** argv) {
  const double f = argc > 1 ? std::atof(argv[1]) : 16;
  const long warm = argc > 2 ? std::atol(argv[2]) : 33333;
  const double ax = argc > 3 ? f : std::sqrt(f), ay = argc > 3 ? 1.0 : std::sqrt(f);
  const Scenario sc = load_scenario("scenarios/stripes.toml", {"run.dt=6e-6", "tray.Lx=" + std::to_string(40 * ax),
                                                               "tray.Ly=" + std::to_string(20 * ay)});
  DiscState s = build_initial_state(sc);
  const Model m = sc.model();
  auto b = make_reference_backend(m, s, {});
  b->advance(std::uint64_t(warm));
  const auto p0 = b->profile();
  const long steps = std::max(20L, long(4e8 / double(s.size())));
  b->advance(std::uint64_t(steps));
  const auto p1 = b->profile();
  std::printf("%g x %g cm, %zu discs:", m.Lx, m.Ly, s.size());
  for (std::size_t k = 0; k < p1.size(); ++k)
    std::printf("  %s %.1f", p1[k].phase.c_str(),
                (p1[k].ticks_per_step * double(warm + steps) - p0[k].ticks_per_step * double(warm)) / double(steps) /
                    double(s.size()));
  // Contacts and list pairs per disc at the end, on a grid of 2 cm cells.
  b->read_state(s);
  const int nx = int(m.Lx / 2), ny = int(m.Ly / 2) + 1;
  std::vector<std::vector<std::size_t>> cell(std::size_t(nx) * ny);
  auto cx = [&](double x) { return std::min(nx - 1, int(x / m.Lx * nx)); };
  auto cy = [&](double y) { return std::max(0, std::min(ny - 1, int(y / 2))); };
  for (std::size_t i = 0; i < s.size(); ++i) cell[std::size_t(cy(s.y[i])) * nx + cx(s.x[i])].push_back(i);
  double contacts = 0, near = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int yy = cy(s.y[i]) + dy, xx = (cx(s.x[i]) + dx + nx) % nx;
        if (yy < 0 || yy >= ny) continue;
        for (std::size_t j : cell[std::size_t(yy) * nx + xx]) {
          if (j == i) continue;
          double ddx = s.x[i] - s.x[j];
          ddx -= m.Lx * std::round(ddx / m.Lx);
          const double ddy = s.y[i] - s.y[j], rc = 0.5 * (s.diameter[i] + s.diameter[j]), d2 = ddx * ddx + ddy * ddy;
          contacts += d2 < rc * rc;
          near += d2 < (rc + 0.15) * (rc + 0.15);
        }
      }
  std::printf("  | contacts %.3f per disc, list pairs %.2f per disc\n", contacts / double(s.size()), near / double(s.size()));
}
