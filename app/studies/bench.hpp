// `trayseg bench`: particle-steps per second of a backend on a scenario, on
// 1 and 2 threads, with a hash that shows every thread count computed the same bits.
// What the machine itself allows is measured too: one thread pinned to each
// core in turn, and independent single-thread copies at once, one per core
// (the ceiling no threaded code can beat). On a shared machine one core is
// often slower than the other, and n threads can then never reach n times one.
// Optionally (bench_parts.hpp): the cost per particle-step, memory per disc
// and packing time as the tray grows (--scale), the Box2D backend's own work
// against bare Steps (--box2d-glue), and every figure in a JSON file (--json).
#pragma once

#include <string>
#include <vector>

namespace trayseg {

struct BenchOptions {
  std::string scenario = "scenarios/stripes.toml";  // scenario file (path)
  std::vector<std::string> overrides;               // key=value
  std::vector<int> threads = {1, 2};                // thread counts compared (threads)
  double seconds = 3;   // wall time per measurement (s)
  int rounds = 3;       // alternating rounds (rounds); the best of each thread count is kept
  bool per_core = true;  // (bool) also one thread pinned to each core: the machine's own ceiling
  // Tray sizes (--scale): the tray's Lx and Ly times sqrt(F) at the same
  // area fractions, so F times the discs (1); empty: not measured.
  std::vector<double> scale;
  double scale_warmup = 0.2;  // simulated time before the sizes are measured (s)
  bool box2d_glue = false;    // (bool) also the Box2D backend's own work against bare b2World::Steps
  std::string json;           // file for every figure as JSON (path); empty: none
  bool lammps = false;        // (bool) also Debian's LAMMPS on the same scene, alternated on one core
};

int bench_command(const BenchOptions& o);

}  // namespace trayseg
