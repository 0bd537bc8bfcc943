// `trayseg bench`: particle-steps per second of a backend on a scenario, on
// 1 and 2 threads, with a hash that shows every thread count computed the same bits.
// What the machine itself allows is measured too: one thread pinned to each
// core in turn, and independent single-thread copies at once, one per core
// (the ceiling no threaded code can beat). On a shared machine one core is
// often slower than the other, and n threads can then never reach n times one.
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
};

int bench_command(const BenchOptions& o);

}  // namespace trayseg
