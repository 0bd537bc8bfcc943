// A progress line on stderr: simulated time, percent, ETA, particle-steps/s.
// On a terminal it is redrawn in place; otherwise a line every few seconds.
#pragma once

#include <unistd.h>

#include <cstdio>

namespace trayseg {

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(isatty(2) == 1) {}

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
    const double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
    std::fprintf(stderr, "%st = %.3f / %.3f s  %5.1f%%  ETA %.0f s  %.3g particle-steps/s%s",
                 tty_ ? "\r" : "", t, total, 100 * frac, eta, wall > 0 ? ps / wall : 0.0,
                 tty_ ? (last ? "\n" : "   ") : "\n");
    std::fflush(stderr);
  }
  bool enabled_, tty_;
  double last_ = -1e300;
};

}  // namespace trayseg
