#include "app/driver/guard.hpp"

#include "physics/model/contact_law.hpp"
#include "app/util/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace trayseg {

namespace {

std::string num(double v) { return format_number(v); }

// Shortest contact time of the model (s): the stiffest pair or wall.
double shortest_contact_time(const Model& m) {
  double tc = 1e300;
  for (int a = 0; a < kSpeciesCount; ++a) {
    tc = std::min(tc, m.wall(a).contact_time);
    for (int b = a; b < kSpeciesCount; ++b) tc = std::min(tc, m.pair(a, b).contact_time);
  }
  return tc;
}

// What to try, by backend; `overlap` selects the advice on soft contacts.
std::string likely_cause(const Model& m, const std::string& backend, bool overlap) {
  if (backend == "box2d")
    return "the time step box2d.dt = " + num(m.dt) +
           " s is too coarse for this density (Box2D finds a contact one Step late, with overlap up to v dt, "
           "and stops bodies at 2 cm per Step): try box2d.dt = " + num(m.dt / 2) + " or box2d.substeps = 2";
  const double tc = shortest_contact_time(m);
  if (m.dt > tc / 20)
    return "dt too large for this density: run.dt = " + num(m.dt) + " s resolves the fastest contact (t_c = " +
           num(tc) + " s) with " + num(tc / m.dt) + " steps; try run.dt = " + num(tc / 20);
  if (overlap)
    return "contacts too soft for these speeds: contact.kn = " + num(m.kn) +
           " g/s^2 lets a pair meeting at v overlap by about v sqrt(m_eff / k_n); raise contact.kn, lower the drive "
           "(tray.amplitude), or start less compressed (init.max_overlap)";
  return "the integration blew up although run.dt = " + num(m.dt) + " s is below t_c/20 = " + num(tc / 20) +
         " s: an initial state with deep overlaps or an extreme setting; rerun with run.dt = " + num(m.dt / 2) +
         " to check";
}

}  // namespace

GuardLimits guard_limits(double init_max_overlap) {
  GuardLimits g;
  g.max_overlap = std::max(0.5, 2.0 * init_max_overlap);
  return g;
}

std::optional<GuardTrip> check_state(const DiscState& s, const Model& m, const std::string& backend,
                                     const GuardLimits& limits) {
  const char* names[] = {"x", "y", "vx", "vy"};
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v[] = {s.x[i], s.y[i], s.vx[i], s.vy[i]};
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(v[k]))
        return GuardTrip{i, std::string(names[k]) + " = " + num(v[k]) + " is not finite",
                         likely_cause(m, backend, false)};
    const double speed = std::hypot(s.vx[i], s.vy[i]);
    if (!(speed <= limits.max_speed))
      return GuardTrip{i, "its speed " + num(speed) + " cm/s is above " + num(limits.max_speed) + " cm/s",
                       likely_cause(m, backend, false)};
    if (!(s.x[i] >= 0 && s.x[i] < m.Lx))
      return GuardTrip{i, "x = " + num(s.x[i]) + " cm is outside [0, Lx = " + num(m.Lx) + ")",
                       "a defect of the backend: it must wrap x into [0, Lx); please report it"};
    if (s.y[i] < -limits.wall_margin || s.y[i] > m.Ly + limits.wall_margin)
      return GuardTrip{i,
                       "its centre y = " + num(s.y[i]) + " cm is beyond the wall y = " +
                           (s.y[i] < 0 ? std::string("0") : num(m.Ly)) + " (speed " +
                           num(std::hypot(s.vx[i], s.vy[i])) + " cm/s)",
                       likely_cause(m, backend, false)};
  }
  return std::nullopt;
}

std::optional<GuardTrip> check_overlap(const DiscState& s, const Model& m, const std::string& backend,
                                       double max_overlap, const GuardLimits& limits) {
  if (!(max_overlap > limits.max_overlap) && std::isfinite(max_overlap)) return std::nullopt;
  // Find the worst pair (or wall): only after the backend reported a bound
  // exceeded, so all pairs are fine.
  double worst = -1;
  std::size_t wi = 0, wj = s.size();  // wj == size: a wall
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = 0.5 * s.diameter[i];
    const double wall = std::max(ri - s.y[i], s.y[i] + ri - m.Ly) / s.diameter[i];
    if (wall > worst) { worst = wall; wi = i; wj = n; }
    for (std::size_t j = i + 1; j < n; ++j) {
      double dx = s.x[i] - s.x[j];
      dx -= m.Lx * std::round(dx / m.Lx);
      const double dy = s.y[i] - s.y[j];
      const double rj = 0.5 * s.diameter[j];
      const double d = ri + rj - std::sqrt(dx * dx + dy * dy);
      const double rel = d / std::min(s.diameter[i], s.diameter[j]);
      if (rel > worst) { worst = rel; wi = i; wj = j; }
    }
  }
  GuardTrip t;
  t.disc = wi;
  t.cause = likely_cause(m, backend, true);
  const std::string bound = " (the bound is " + num(limits.max_overlap) + ")";
  if (n == 0) {
    t.what = "the backend reports an overlap of " + num(max_overlap) + " D" + bound;
  } else if (wj == n) {
    t.what = "it overlaps the wall by " + num(worst) + " of its diameter" + bound + "; the backend reports " +
             num(max_overlap) + " D";
  } else {
    t.what = "it overlaps disc " + std::to_string(wj) + " (dump id " + std::to_string(wj + 1) + ") by " +
             num(worst) + " of the smaller diameter" + bound + ", relative speed " +
             num(std::hypot(s.vx[wi] - s.vx[wj], s.vy[wi] - s.vy[wj])) + " cm/s; the backend reports " +
             num(max_overlap) + " D";
  }
  return t;
}

std::string describe(const GuardTrip& trip, const DiscState& s, std::uint64_t step, double t,
                     const std::string& backend) {
  std::string species = "?";
  if (trip.disc < s.size()) species = s.species[trip.disc] == 0 ? "big" : "small";
  return "disc " + std::to_string(trip.disc) + " (dump id " + std::to_string(trip.disc + 1) + ", " + species +
         ") at step " + std::to_string(step) + " (t = " + num(t) + " s), backend " + backend + ": " + trip.what +
         "; likely cause: " + trip.cause;
}

}  // namespace trayseg
