// The reference backend: the paper's spring-dashpot model, integrated with a
// symmetric splitting (kick-drift-OU-drift-kick, "BAOAB"):
//
//   B  v += dt/2 F(x_n, v*_n) / M          contact and wall forces
//   A  x += dt/2 v
//   O  v  = exact drag-and-noise update over dt (tray_bath.hpp)
//   A  x += dt/2 v
//      F(x_{n+1}, v*_{n+1}) with v* = the velocity at this point
//   B  v += dt/2 F / M
//
// Second order in dt for the conservative part; the dashpot sees v*, the
// velocity after the first kick and the OU step (LAMMPS's velocity-Verlet
// does the same with its half-step velocity). Drag and noise are exact for
// a free disc at any dt.
//
// This file holds the step; reference_lists.cpp the renumbering, the
// neighbour list and the thread split; reference_state.cpp reading the
// state, checkpoints and diagnostics.
#include "physics/reference/reference_impl.hpp"

#include "physics/model/contact_law.hpp"
#include "physics/model/geometry.hpp"
#include "physics/reference/first_half_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace trayseg {

ReferenceBackend::ReferenceBackend(const Model& m, const DiscState& init, const ReferenceOptions& opt)
    : m_(m), opt_(opt), bath_(m.bath()) {
  if (opt.threads < 1) throw std::invalid_argument("threads must be >= 1");
  if (opt.sweep_steps < 1 || opt.sweep_steps > kMaxSweepSteps)
    throw std::invalid_argument("sweep_steps must be in [1, " + std::to_string(kMaxSweepSteps) + "]");
  const std::size_t n = init.size();
  threads_ = std::max(1, std::min<int>(opt.threads, int(n / 64) + 1));
  one_loop_ = n / std::size_t(threads_) >= opt.one_loop_from;
  if (n / std::size_t(threads_) >= opt.sweep_from) sweep_steps_ = opt.sweep_steps;
  share_.assign(std::size_t(threads_), 1.0 / threads_);
  workers_.resize(std::size_t(threads_));
  x_.assign(init.x.begin(), init.x.end());
  y_.assign(init.y.begin(), init.y.end());
  vx_.assign(init.vx.begin(), init.vx.end());
  vy_.assign(init.vy.begin(), init.vy.end());
  xn_ = x_; yn_ = y_; vxn_ = vx_; vyn_ = vy_;
  if (sweep_steps_ > 1) {
    xm_ = x_; ym_ = y_; vxm_ = vx_; vym_ = vy_;
    fx_start_.assign(n, 0); fy_start_.assign(n, 0);
  }
  species_ = init.species; fixed_ = init.fixed;
  radius_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    radius_[i] = 0.5 * init.diameter[i];
    if (fixed_[i]) vx_[i] = vy_[i] = 0;
  }
  fx_.assign(n, 0); fy_.assign(n, 0);
  wall_bottom_.assign(n, 0); wall_top_.assign(n, 0);
  fixed_ix_.assign(n, 0); fixed_iy_.assign(n, 0);
  id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) id_[i] = std::uint32_t(i);
  for (int a = 0; a < kSpeciesCount; ++a) {
    inv_mass_[a] = 1.0 / m.species[a].mass;
    wall_gm_[a] = m.wall(a).gamma_meff;
    for (int b = 0; b < kSpeciesCount; ++b) pair_gm_[a][b] = m.pair(a, b).gamma_meff;
  }
  rebuild(current());
  compute_forces_serial();
}

// A block of steps, on one thread or on threads_: each thread owns a range
// of discs (split_), which changes only at a neighbour-list rebuild, and
// runs the whole block on it (run_block), meeting the others once per step.
void ReferenceBackend::advance(std::uint64_t nsteps) {
  if (nsteps == 0) return;
  if (sweep_steps_ > 1) {
    // Sweeps rotate through three buffers (reference_sweep.cpp).
    const Buffers buf{{view(x_, y_, vx_, vy_), view(xn_, yn_, vxn_, vyn_), view(xm_, ym_, vxm_, vym_)}};
    if (threads_ == 1) {
      cur_ = run_sweeps(0, nsteps, buf);
    } else {
      start_pool();
      pool_->run([&](int t) {
        const int c = run_sweeps(std::size_t(t), nsteps, buf);
        if (t == 0) cur_ = c;
      });
    }
    if (cur_ == 1) {
      std::swap(x_, xn_); std::swap(y_, yn_); std::swap(vx_, vxn_); std::swap(vy_, vyn_);
    } else if (cur_ == 2) {
      std::swap(x_, xm_); std::swap(y_, ym_); std::swap(vx_, vxm_); std::swap(vy_, vym_);
    }
    step_ += nsteps;
    profiled_steps_ += nsteps;
    return;
  }
  // Two buffers of positions and velocities: step k reads one and writes
  // the other, so the forces of step k (which read the written buffer)
  // never race with the moves of step k + 1 (which write the first one):
  // one barrier per step is enough.
  const View a = view(x_, y_, vx_, vy_), b = view(xn_, yn_, vxn_, vyn_);
  if (threads_ == 1) {
    run_block(0, nsteps, a, b);
  } else {
    start_pool();
    pool_->run([&](int t) { run_block(std::size_t(t), nsteps, a, b); });
  }
  if (nsteps % 2 == 1) {  // the state is in the second buffer: make it the first
    std::swap(x_, xn_); std::swap(y_, yn_); std::swap(vx_, vxn_); std::swap(vy_, vyn_);
  }
  step_ += nsteps;
  profiled_steps_ += nsteps;
}

void ReferenceBackend::start_pool() {
  if (pool_) return;
  pool_ = std::make_unique<WorkerPool>(threads_);
  barrier_ = std::make_unique<SpinBarrier>(threads_);
}

// Thread t's part of a block: its steps, then the block's last kick.
void ReferenceBackend::run_block(std::size_t t, std::uint64_t nsteps, View a, View b) {
  Stopwatch clock;
  View in = a, out = b;
  for (std::uint64_t s = 0; s < nsteps; ++s) {
    step(t, step_ + s, s > 0, in, out, clock);
    std::swap(in, out);
  }
  StepProfile& time = workers_[t].time;
  sync(t);  // the others' last forces read this thread's velocities
  clock.stamp(time.wait);
  final_kick(split_[t], split_[t + 1], in);
  clock.stamp(time.final_kick);
}

// Step k of thread t's discs, from state `in` to `out`, phase by phase.
// On one thread the barrier is no barrier (arrive, depart and sync cost a
// branch), its inner discs are all of them and the outer ones none.
void ReferenceBackend::step(std::size_t t, std::uint64_t k, bool pending, View in, View out, Stopwatch& clock) {
  Worker& w = workers_[t];
  StepProfile& time = w.time;
  // 1. B A O A of its discs; arrive at the step barrier, calling for a
  // rebuild if they moved far enough.
  const bool moved = first_half(split_[t], split_[t + 1], k, pending, in, out) > rebuild_trigger();
  const SpinBarrier::Arrival arrival = arrive(t, moved);
  clock.stamp(time.first_half);
  // 2. The forces on its inner discs, whose neighbours are all its own
  // (build_list): time another thread is late is spent here, not waiting.
  if (!moved) forces(inner_[t].lo, inner_[t].hi, out, w.impulses);
  clock.stamp(time.inner_forces);
  // 3. Depart: wait for the others' first halves. If any thread called for
  // a rebuild, the list is rebuilt and the inner forces are done again.
  const bool rebuilt = depart(t, arrival);
  if (rebuilt) rebuild_together(t, out);
  // Every thread spent the rebuild on it, not waiting; the rebuild's ticks
  // exceed the interval only if the cores' counters disagree.
  const std::uint64_t interval = clock.lap(), rebuild = rebuilt ? last_rebuild_ticks_ : 0;
  const std::uint64_t wait = interval > rebuild ? interval - rebuild : 0;
  time.wait += wait;
  time.wait_steps.add(wait);
  // 4. The forces on its outer discs (all of them after a rebuild).
  const std::size_t lo = split_[t], hi = split_[t + 1];
  if (rebuilt) {
    forces(lo, hi, out, w.impulses);
  } else {
    forces(lo, inner_[t].lo, out, w.impulses);
    forces(inner_[t].hi, hi, out, w.impulses);
  }
  clock.stamp(time.outer_forces);
  // 5. The step's forces are final: add its wall and held-disc forces to the impulses.
  add_impulses(w.impulses);
  clock.stamp(time.impulses);
  ++w.steps;
}

// A rebuild called for at the step barrier: each thread drops the impulses
// of its inner forces (computed again after it), and thread 0 re-splits the
// discs and rebuilds the list while the others wait.
void ReferenceBackend::rebuild_together(std::size_t t, View s) {
  workers_[t].impulses.clear();
  sync(t);  // every thread is done with the old list
  if (t == 0) {
    const std::uint64_t r0 = read_ticks();
    rebalance();
    rebuild(s);
    last_rebuild_ticks_ = read_ticks() - r0;
    workers_[0].time.rebuild += last_rebuild_ticks_;
  }
  sync(t);
}

// The step barrier, or nothing to wait for on one thread.
SpinBarrier::Arrival ReferenceBackend::arrive(std::size_t t, bool flag) {
  return barrier_ ? barrier_->arrive(int(t), flag) : SpinBarrier::Arrival{0, flag};
}
bool ReferenceBackend::depart(std::size_t t, SpinBarrier::Arrival a) {
  return barrier_ ? barrier_->depart(int(t), a) : a.flag;
}
void ReferenceBackend::sync(std::size_t t) {
  if (barrier_) barrier_->wait(int(t));
}

std::vector<Backend::PhaseTime> ReferenceBackend::profile() const {
  StepProfile sum;
  for (const Worker& w : workers_) sum += w.time;
  return phase_times(sum, threads_, profiled_steps_);
}

// B (kick), A (drift), O (drag and noise), A (drift) for discs [lo, hi).
// `pending`: the previous step's last kick is still to be applied; it is
// a separate addition so that the bits do not depend on how a run is
// split into blocks. Returns the largest squared displacement since the
// last neighbour-list build (cm^2).
double ReferenceBackend::first_half(std::size_t lo, std::size_t hi, std::uint64_t step, bool pending, View in,
                                    View out) {
  return first_half(lo, hi, step, bath_.coefficients(step), pending, in, out);
}

// The same with the step's bath constants k = bath_.coefficients(step)
// given (a sweep computes them once per step, not once per chunk).
double ReferenceBackend::first_half(std::size_t lo, std::size_t hi, std::uint64_t step,
                                    const TrayBath::StepCoefficients& k, bool pending, View in, View out) {
  const double hdt = 0.5 * m_.dt;
  if (!bath_.noise_on() || bath_.distribution() == NoiseDistribution::Uniform) {
    // The same operations in SIMD lanes, with the same bits.
    FirstHalfLanes a;
    a.lo = lo; a.hi = hi;
    a.x = in.x; a.y = in.y; a.vx = in.vx; a.vy = in.vy;
    a.x_out = out.x; a.y_out = out.y; a.vx_out = out.vx; a.vy_out = out.vy;
    a.fx = fx_.data(); a.fy = fy_.data(); a.x0 = x0_.data(); a.y0 = y0_.data();
    a.species = species_.data(); a.fixed = fixed_.data(); a.id = id_.data();
    a.hdt = hdt;
    a.pending = pending;
    for (int sp = 0; sp < kSpeciesCount; ++sp) a.inv_mass[sp] = inv_mass_[sp];
    set_bath_step(a, bath_, k, step);
    return first_half_lanes(a);
  }
  double dmax = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    if (fixed_[i]) {
      out.x[i] = in.x[i]; out.y[i] = in.y[i]; out.vx[i] = 0; out.vy[i] = 0;
      continue;
    }
    const int sp = species_[i];
    const double ax = fx_[i] * inv_mass_[sp], ay = fy_[i] * inv_mass_[sp];
    double vx = in.vx[i], vy = in.vy[i];
    if (pending) { vx += hdt * ax; vy += hdt * ay; }
    vx += hdt * ax;
    vy += hdt * ay;
    double x = in.x[i] + hdt * vx, y = in.y[i] + hdt * vy;
    bath_.apply(k, sp, id_[i], step, vx, vy);
    x += hdt * vx;
    y += hdt * vy;
    out.x[i] = x; out.y[i] = y; out.vx[i] = vx; out.vy[i] = vy;
    const double ddx = x - x0_[i], ddy = y - y0_[i];
    dmax = std::max(dmax, ddx * ddx + ddy * ddy);
  }
  return dmax;
}

// The contact law of both force loops: the pair force and the walls'
// forces, with the state's arrays and the law's constants copied into a
// local object, so that the compiler keeps them in registers across the
// stores of forces_one_loop (a member read after a store of a double is
// read again, as the store might have changed it).
struct ReferenceBackend::ContactLaw {
  const double *x, *y, *vx, *vy, *rad;
  const std::uint8_t *species, *fixed;
  const double (*pair_gm)[kSpeciesCount];  // gamma_n m_eff (g/s)
  const double* wall_gm;                   // (g/s)
  double kn, Lx, Ly;                       // (dyn/cm, cm, cm)

  // The force on disc i (at xi, yi with velocity vxi, vyi and radius ri)
  // from disc j, added to fx, fy if they overlap.
  void add_pair(std::size_t i, std::size_t j, double xi, double yi, double vxi, double vyi, double ri,
                double& fx, double& fy) const {
    const double dx = minimum_image_wrapped(xi - x[j], Lx);
    const double dy = yi - y[j];
    const double rc = ri + rad[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 >= rc * rc || r2 == 0.0) return;
    const double r = std::sqrt(r2);
    const double nx = dx / r, ny = dy / r;
    const double vn = (vxi - vx[j]) * nx + (vyi - vy[j]) * ny;
    const int si = species[i];
    // A fixed disc is an infinite mass: m_eff is the moving partner's mass.
    const double gm = fixed[j]   ? wall_gm[si]
                      : fixed[i] ? wall_gm[species[j]]
                                 : pair_gm[si][species[j]];
    const double f = normal_force(kn, gm, rc - r, vn);
    fx += f * nx;
    fy += f * ny;
  }

  // The walls' forces on disc i, added to fy, and i's wall and fixed-disc
  // impulses, once its neighbours' forces fx, fy are summed.
  void add_walls(std::size_t i, double yi, double vyi, double ri, double fx, double& fy,
                 std::vector<Impulse>& impulses) const {
    const int si = species[i];
    if (yi < ri) {  // wall y = 0, normal +y
      const double f = normal_force(kn, wall_gm[si], ri - yi, vyi);
      fy += f;
      impulses.push_back({Impulse::Bottom, std::uint32_t(i), f, 0.0});
    }
    if (yi > Ly - ri) {  // wall y = Ly, normal -y
      const double f = normal_force(kn, wall_gm[si], yi + ri - Ly, -vyi);
      fy -= f;
      impulses.push_back({Impulse::Top, std::uint32_t(i), f, 0.0});
    }
    if (fixed[i]) impulses.push_back({Impulse::Fixed, std::uint32_t(i), fx, fy});
  }
};

inline ReferenceBackend::ContactLaw ReferenceBackend::contact_law(View s) const {
  return {s.x, s.y, s.vx, s.vy, radius_.data(), species_.data(), fixed_.data(),
          pair_gm_, wall_gm_, m_.kn, m_.Lx, m_.Ly};
}

void ReferenceBackend::forces(std::size_t lo, std::size_t hi, View s, std::vector<Impulse>& out) {
  if (one_loop_) return forces_one_loop(lo, hi, s, out);
  for (std::size_t i = lo; i < hi; ++i) force_on(i, s, out);
}

// force_on for discs [lo, hi) as one loop over their list entries, then
// the walls and held discs per disc. Each disc's sum starts at 0 and runs
// over its list in the same order as in force_on, so the bits are the
// same; what it saves is the loop exit at every disc, mispredicted once
// the tray's sequence of list lengths is too long for the branch predictor
// to learn (docs/speed.md).
void ReferenceBackend::forces_one_loop(std::size_t lo, std::size_t hi, View s, std::vector<Impulse>& out) {
  const ContactLaw law = contact_law(s);
  double *fx = fx_.data(), *fy = fy_.data();
  for (std::size_t i = lo; i < hi; ++i) fx[i] = fy[i] = 0;
  const std::uint32_t* nb = nl_.entries();
  const std::uint32_t* own = nl_.owners();
  const std::uint32_t end = nl_.offset(hi);
  for (std::uint32_t e = nl_.offset(lo); e < end; ++e) {
    const std::uint32_t i = own[e];
    law.add_pair(i, nb[e], s.x[i], s.y[i], s.vx[i], s.vy[i], law.rad[i], fx[i], fy[i]);
  }
  for (std::size_t i = lo; i < hi; ++i) law.add_walls(i, s.y[i], s.vy[i], law.rad[i], fx[i], fy[i], out);
}

void ReferenceBackend::add_impulses(std::vector<Impulse>& list) {
  const double dt = m_.dt;
  for (const Impulse& p : list) {
    switch (p.kind) {
      case Impulse::Bottom: wall_bottom_[p.disc] += p.fx * dt; break;
      case Impulse::Top: wall_top_[p.disc] += p.fx * dt; break;
      case Impulse::Fixed:
        fixed_ix_[p.disc] += p.fx * dt;
        fixed_iy_[p.disc] += p.fy * dt;
        break;
    }
  }
  list.clear();
}

// The last B of a block, so that read_state sees full-step velocities.
void ReferenceBackend::final_kick(std::size_t lo, std::size_t hi, View s) {
  const double hdt = 0.5 * m_.dt;
  for (std::size_t i = lo; i < hi; ++i) {
    if (fixed_[i]) continue;
    const int sp = species_[i];
    s.vx[i] += hdt * (fx_[i] * inv_mass_[sp]);
    s.vy[i] += hdt * (fy_[i] * inv_mass_[sp]);
  }
}

void ReferenceBackend::compute_forces_serial() {
  std::vector<Impulse> none;  // no step has applied these forces yet
  for (std::size_t i = 0; i < x_.size(); ++i) force_on(i, current(), none);
}

// Force on disc i from its neighbours and the walls, in state s; the wall
// and fixed-disc forces also go to `impulses`. Inline, as the step's
// innermost call (GCC -O3 calls it per disc otherwise: an external function
// called from five places), and so used in this file only.
inline void ReferenceBackend::force_on(std::size_t i, View s, std::vector<Impulse>& impulses) {
  const ContactLaw law = contact_law(s);
  const double xi = s.x[i], yi = s.y[i], vxi = s.vx[i], vyi = s.vy[i], ri = radius_[i];
  double fx = 0, fy = 0;
  for (const std::uint32_t* p = nl_.begin(i); p != nl_.end(i); ++p)
    law.add_pair(i, *p, xi, yi, vxi, vyi, ri, fx, fy);
  law.add_walls(i, yi, vyi, ri, fx, fy, impulses);
  fx_[i] = fx;
  fy_[i] = fy;
}

std::unique_ptr<Backend> make_reference_backend(const Model& model, const DiscState& init,
                                                const ReferenceOptions& options) {
  return std::make_unique<ReferenceBackend>(model, init, options);
}

}  // namespace trayseg
