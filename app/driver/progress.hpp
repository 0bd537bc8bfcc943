// A progress line on stderr: simulated time, percent, ETA, particle-steps/s.
// On a terminal it is redrawn in place; otherwise a line every few seconds.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace trayseg {

class Progress {
 public:
  // t_start: the simulated time this part of the run starts from (s); a
  // resumed run's ETA comes from the pace of this part alone.
  explicit Progress(bool enabled, double t_start = 0)
      : enabled_(enabled), tty_(isatty(2) == 1), t_start_(t_start) {}

  void update(double t, double total, double wall, double particle_steps) {
    if (!enabled_) return;
    const double every = tty_ ? 0.2 : 5.0;  // seconds of wall time between prints
    if (wall - last_ < every) return;
    last_ = wall;
    print(t, total, wall, particle_steps, false);
  }
  void finish(double t, double total, double wall, double particle_steps) {
    if (enabled_) print(t, total, wall, particle_steps, true);
  }

 private:
  void print(double t, double total, double wall, double ps, bool last) {
    const double frac = total > 0 ? t / total : 1;
    const double done = total > t_start_ ? (t - t_start_) / (total - t_start_) : 1;  // of this part
    const double eta = done > 0 ? std::max(0.0, wall * (1 - done) / done) : 0;  // t may pass total by rounding
    std::fprintf(stderr, "%st = %.3f / %.3f s  %5.1f%%  ETA %.0f s  %.3g particle-steps/s%s",
                 tty_ ? "\r" : "", t, total, 100 * frac, eta, wall > 0 ? ps / wall : 0.0,
                 tty_ ? (last ? "\n" : "   ") : "\n");
    std::fflush(stderr);
  }
  bool enabled_, tty_;
  double t_start_ = 0;  // (s)
  double last_ = -1e300;
};

}  // namespace trayseg
