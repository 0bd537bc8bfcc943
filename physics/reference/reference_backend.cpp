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
#include "physics/backend.hpp"
#include "physics/blob.hpp"
#include "physics/reference/reference_backend.hpp"
#include "physics/reference/neighbor_list.hpp"
#include "physics/reference/threads.hpp"
#include "physics/reference/tick_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace trayseg {
namespace {

using Doubles = std::vector<double, CacheAligned<double>>;
constexpr std::size_t kDiscsPerLine = kCacheLine / sizeof(double);

class ReferenceBackend final : public Backend {
 public:
  ReferenceBackend(const Model& m, const DiscState& init, const ReferenceOptions& opt)
      : m_(m), opt_(opt), bath_(m.bath()) {
    if (opt.threads < 1) throw std::invalid_argument("threads must be >= 1");
    const std::size_t n = init.size();
    threads_ = std::max(1, std::min<int>(opt.threads, int(n / 64) + 1));
    share_.assign(std::size_t(threads_), 1.0 / threads_);
    busy_.resize(std::size_t(threads_));
    x_.assign(init.x.begin(), init.x.end());
    y_.assign(init.y.begin(), init.y.end());
    vx_.assign(init.vx.begin(), init.vx.end());
    vy_.assign(init.vy.begin(), init.vy.end());
    xn_ = x_; yn_ = y_; vxn_ = vx_; vyn_ = vy_;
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

  std::string name() const override { return "reference"; }
  int threads() const override { return threads_; }
  std::uint64_t step_count() const override { return step_; }
  const Model& model() const override { return m_; }

  void set_fixed(std::size_t disc, bool f) override {
    const std::size_t i = slot_.at(disc);
    fixed_[i] = f ? 1 : 0;
    if (f) vx_[i] = vy_[i] = 0;
  }

  void read_state(DiscState& out) const override {
    const std::size_t n = x_.size();
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      double xi = std::fmod(x_[i], m_.Lx);
      if (xi < 0) xi += m_.Lx;
      if (xi >= m_.Lx) xi -= m_.Lx;
      const std::size_t k = id_[i];  // the caller's numbering
      out.x[k] = xi;
      out.y[k] = y_[i];
      out.vx[k] = vx_[i];
      out.vy[k] = vy_[i];
      out.diameter[k] = 2.0 * radius_[i];
      out.species[k] = species_[i];
      out.fixed[k] = fixed_[i];
    }
  }

  void advance(std::uint64_t nsteps) override {
    if (nsteps == 0) return;
    const std::size_t n = x_.size();
    const int nthreads = threads_;
    // Two buffers of positions and velocities: step k reads one and writes
    // the other, so the forces of step k (which read the written buffer)
    // never race with the moves of step k + 1 (which write the first one):
    // one barrier per step is enough.
    const View a = view(x_, y_, vx_, vy_), b = view(xn_, yn_, vxn_, vyn_);
    if (nthreads == 1) {
      View in = a, out = b;
      Busy& busy = busy_[0];
      for (std::uint64_t s = 0; s < nsteps; ++s) {
        const std::uint64_t c0 = read_ticks();
        const double d2 = first_half(0, n, step_ + s, s > 0, in, out);
        const std::uint64_t c1 = read_ticks();
        if (d2 > rebuild_trigger()) rebuild(out);
        const std::uint64_t c2 = read_ticks();
        forces(0, n, out, busy.impulses);
        add_impulses(busy.impulses);
        busy.first_half += c1 - c0;
        rebuild_ticks_ += c2 - c1;
        busy.forces += read_ticks() - c2;
        std::swap(in, out);
      }
      final_kick(0, n, in);
    } else {
      // The workers run the whole block; each thread owns a range of
      // discs, which changes only at a neighbour-list rebuild. A step:
      // the first half of its discs; arrive at the barrier; the forces on
      // its inner discs (their neighbours are all its own, see build_list);
      // depart, i.e. wait for the others' first halves; the forces on its
      // outer discs. Time one thread is late is thus absorbed by the
      // others' inner forces. If the barrier calls for a rebuild, the
      // inner forces computed before it are computed again after it.
      SpinBarrier barrier(nthreads);
      if (!pool_) pool_ = std::make_unique<WorkerPool>(nthreads);
      pool_->run([&](int thread) {
        const std::size_t t = std::size_t(thread);
        std::size_t lo = split_[t], hi = split_[t + 1];
        View in = a, out = b;
        Busy& busy = busy_[t];
        for (std::uint64_t s = 0; s < nsteps; ++s) {
          const std::uint64_t c0 = read_ticks();
          const bool moved = first_half(lo, hi, step_ + s, s > 0, in, out) > rebuild_trigger();
          const SpinBarrier::Arrival arrival = barrier.arrive(int(t), moved);
          const std::uint64_t c0e = read_ticks();
          busy.first_half += c0e - c0;
          if (!moved) forces(inner_[t].lo, inner_[t].hi, out, busy.impulses);
          const std::uint64_t c0f = read_ticks();
          busy.forces += c0f - c0e;
          const bool rebuilt = barrier.depart(int(t), arrival);
          if (rebuilt) {  // some thread's discs moved far enough for a rebuild
            busy.impulses.clear();  // of the inner forces, which are computed again below
            barrier.wait(int(t));   // every thread is done with the old list
            if (t == 0) {
              const std::uint64_t r0 = read_ticks();
              rebalance();
              rebuild(out);
              last_rebuild_ticks_ = read_ticks() - r0;
              rebuild_ticks_ += last_rebuild_ticks_;
            }
            barrier.wait(int(t));
            lo = split_[t];
            hi = split_[t + 1];
          }
          const std::uint64_t c1 = read_ticks();
          // Every thread spent the rebuild on it, not at the barrier; below 0
          // only if the cores' counters disagree.
          const std::int64_t waited = std::int64_t(c1 - c0f) - std::int64_t(rebuilt ? last_rebuild_ticks_ : 0);
          const std::uint64_t wait = std::uint64_t(std::max<std::int64_t>(0, waited));
          busy.wait += wait;
          busy.wait_steps.add(wait);
          if (rebuilt) {
            forces(lo, hi, out, busy.impulses);
          } else {
            forces(lo, inner_[t].lo, out, busy.impulses);
            forces(inner_[t].hi, hi, out, busy.impulses);
          }
          add_impulses(busy.impulses);
          busy.forces += read_ticks() - c1;
          ++busy.steps;
          std::swap(in, out);
        }
        barrier.wait(int(t));  // the others' last forces read this thread's velocities
        final_kick(lo, hi, in);
      });
    }
    if (nsteps % 2 == 1) {  // the state is in the second buffer: make it the first
      std::swap(x_, xn_); std::swap(y_, yn_); std::swap(vx_, vxn_); std::swap(vy_, vyn_);
    }
    step_ += nsteps;
    profiled_steps_ += nsteps;
  }

  std::vector<PhaseTime> profile() const override {
    if (profiled_steps_ == 0) return {};
    double fh = 0, f = 0, w = 0;
    TickHistogram waits;
    for (const Busy& b : busy_) {
      fh += double(b.first_half);
      f += double(b.forces);
      w += double(b.wait);
      waits.merge(b.wait_steps);
    }
    const double per = 1.0 / (double(profiled_steps_) * double(threads_));
    std::vector<PhaseTime> p = {{"kick, drift, drag and noise", fh * per}, {"contact forces", f * per}};
    if (threads_ > 1)
      p.push_back({"waiting at the step barrier", w * per, waits.quantile(0.5), waits.quantile(0.9), waits.quantile(0.99)});
    // One thread rebuilds while the others wait: the phases add up to a step.
    p.push_back({"neighbour-list rebuilds (one thread)", double(rebuild_ticks_) / double(profiled_steps_)});
    return p;
  }

  // Everything the next step reads. The neighbour list is rebuilt from the
  // positions of its last build, so it is the same list in the same order.
  std::vector<std::uint8_t> save() const override {
    BlobWriter w;
    w.put(std::uint64_t(x_.size()));
    w.put(step_); w.put(diag_step_);
    for (const auto* v : {&x_, &y_, &vx_, &vy_, &fx_, &fy_, &x0_, &y0_, &wall_bottom_, &wall_top_,
                          &fixed_ix_, &fixed_iy_, &radius_})
      w.put(*v);
    w.put(fixed_);
    w.put(species_);
    w.put(id_);
    return w.take();
  }

  // All or nothing: a blob that does not fit leaves the backend as it was.
  void restore(const std::vector<std::uint8_t>& blob) override {
    BlobReader r(blob);
    std::uint64_t n = 0, step = 0, diag_step = 0;
    r.get(n);
    if (n != x_.size())
      throw std::runtime_error("checkpoint blob: holds " + std::to_string(n) + " discs, this backend has " +
                               std::to_string(x_.size()));
    r.get(step); r.get(diag_step);
    Doubles v[13];
    for (auto& a : v) r.get_sized(a, n);
    std::vector<std::uint8_t> fixed, species;
    std::vector<std::uint32_t> id;
    r.get_sized(fixed, n);
    r.get_sized(species, n);
    r.get_sized(id, n);
    r.expect_end();
    // Values the next step can use: finite, near the tray (x is wrapped only
    // at list rebuilds, so it may lie a little outside [0, Lx)), real discs.
    for (std::size_t i = 0; i < n; ++i) {
      const double x = v[0][i], y = v[1][i], x0 = v[6][i], y0 = v[7][i], r = v[12][i];
      bool ok = x > -m_.Lx && x < 2 * m_.Lx && y > -m_.Ly && y < 2 * m_.Ly && x0 >= 0 && x0 < m_.Lx &&
                y0 > -m_.Ly && y0 < 2 * m_.Ly && r > 0 && r < m_.Ly && species[i] < kSpeciesCount;
      for (int k = 2; k < 12; ++k) ok = ok && std::isfinite(v[k][i]);
      if (!ok) throw std::runtime_error("checkpoint blob: disc slot " + std::to_string(i) +
                                        " has a position, velocity, force or radius no run can reach");
    }
    {  // id must be a permutation of 0 .. n-1
      std::vector<std::uint8_t> seen(n, 0);
      for (std::uint32_t k : id)
        if (k >= n || seen[k]++) throw std::runtime_error("checkpoint blob: bad disc numbering");
    }
    // Of this backend's discs: each keeps its radius and species (a blob of
    // another scenario with as many discs would otherwise run under this
    // one's model), and a disc is held or not.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t now = slot_[id[i]];
      if (v[12][i] != radius_[now] || species[i] != species_[now] || fixed[i] > 1)
        throw std::runtime_error("checkpoint blob: disc " + std::to_string(id[i]) +
                                 " has another radius, species or hold flag than this backend's (a blob of another "
                                 "scenario?)");
    }
    step_ = step; diag_step_ = diag_step;
    Doubles* dst[] = {&x_, &y_, &vx_, &vy_, &fx_, &fy_, &x0_, &y0_, &wall_bottom_, &wall_top_,
                      &fixed_ix_, &fixed_iy_, &radius_};
    for (int k = 0; k < 13; ++k) dst[k]->swap(v[k]);
    fixed_.swap(fixed);
    species_.swap(species);
    id_.swap(id);
    xn_ = x_; yn_ = y_; vxn_ = vx_; vyn_ = vy_;
    build_list();
  }

  Diagnostics take_diagnostics() override {
    Diagnostics d;
    d.elapsed = double(step_ - diag_step_) * m_.dt;
    double bottom = 0, top = 0;
    for (std::size_t k = 0; k < x_.size(); ++k) {  // in the caller's numbering: sums in a fixed order
      const std::size_t i = slot_[k];
      bottom += wall_bottom_[i];
      top += wall_top_[i];
      wall_bottom_[i] = wall_top_[i] = 0;
      if (fixed_[i]) {
        d.fixed_index.push_back(std::uint32_t(k));
        d.fixed_force_x.push_back(d.elapsed > 0 ? fixed_ix_[i] / d.elapsed : fx_[i]);
        d.fixed_force_y.push_back(d.elapsed > 0 ? fixed_iy_[i] / d.elapsed : fy_[i]);
      }
      fixed_ix_[i] = fixed_iy_[i] = 0;
    }
    if (d.elapsed > 0) {
      d.wall_force_bottom = bottom / d.elapsed;
      d.wall_force_top = top / d.elapsed;
    }
    d.max_overlap = max_overlap();
    diag_step_ = step_;
    return d;
  }

 private:
  double rebuild_trigger() const { return 0.25 * opt_.skin * opt_.skin; }  // (skin/2)^2 (cm^2)

  // B (kick), A (drift), O (drag and noise), A (drift) for discs [lo, hi).
  // `pending`: the previous step's last kick is still to be applied; it is
  // a separate addition so that the bits do not depend on how a run is
  // split into blocks. Returns the largest squared displacement since the
  // last neighbour-list build (cm^2).
  struct View {
    double *x, *y, *vx, *vy;
  };
  static View view(Doubles& x, Doubles& y, Doubles& vx, Doubles& vy) {
    return {x.data(), y.data(), vx.data(), vy.data()};
  }
  View current() { return view(x_, y_, vx_, vy_); }

  double first_half(std::size_t lo, std::size_t hi, std::uint64_t step, bool pending, View in,
                    View out) {
    const double hdt = 0.5 * m_.dt;
    const TrayBath::StepCoefficients k = bath_.coefficients(step);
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

  // Wall and fixed-disc forces of one step (dyn), kept until the step's
  // forces are final and then added to the impulses as f dt: forces that
  // are computed again after a rebuild must not count twice.
  struct Impulse {
    enum Kind : std::uint32_t { Bottom, Top, Fixed } kind;
    std::uint32_t disc;
    double fx, fy;  // Bottom, Top: fx is the wall's force on the disc along its normal
  };
  void forces(std::size_t lo, std::size_t hi, View s, std::vector<Impulse>& out) {
    for (std::size_t i = lo; i < hi; ++i) force_on(i, s, out);
  }
  void add_impulses(std::vector<Impulse>& list) {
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
  void final_kick(std::size_t lo, std::size_t hi, View s) {
    const double hdt = 0.5 * m_.dt;
    for (std::size_t i = lo; i < hi; ++i) {
      if (fixed_[i]) continue;
      const int sp = species_[i];
      s.vx[i] += hdt * (fx_[i] * inv_mass_[sp]);
      s.vy[i] += hdt * (fy_[i] * inv_mass_[sp]);
    }
  }

  void rebuild(View s) {
    const std::size_t n = x_.size();
    for (std::size_t i = 0; i < n; ++i) {
      double& x = s.x[i];
      if (x >= m_.Lx) x -= m_.Lx;
      else if (x < 0) x += m_.Lx;
      if (x >= m_.Lx || x < 0) {  // moved more than Lx: only a blown-up state does this
        x = std::fmod(x, m_.Lx);
        if (x < 0) x += m_.Lx;
      }
    }
    sort_spatially(s);
    x0_.assign(s.x, s.x + n);
    y0_.assign(s.y, s.y + n);
    build_list();
  }

  // Renumber the discs internally in columns along x (then rows along y),
  // so that a thread's range of discs is a band of the tray and the discs it
  // reads are mostly its own: the other core's cache lines are touched only
  // at the band's edges. Ties keep the caller's numbering, so the order is a
  // function of the positions alone. Nothing in the results depends on the
  // numbering: noise is keyed by the caller's number, neighbour lists are
  // summed in that number's order, and diagnostics are summed in it too.
  void sort_spatially(View s) {
    const std::size_t n = x_.size();
    const double w = 1.0;  // column and row width (cm)
    const int ncy = std::max(1, int(std::ceil(m_.Ly / w)) + 2);
    std::vector<std::uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Clamped before the conversion (NaN goes to 0): a blown-up state must not make it undefined.
      auto cell = [](double v, double hi) { return v >= 0 ? (v <= hi ? int(v) : int(hi)) : 0; };
      const int cx = cell(s.x[i] / w, 1e6);
      const int cy = std::min(ncy - 1, cell(s.y[i] / w + 1, double(ncy - 1)));
      key[i] = ((std::uint64_t(cx) * std::uint64_t(ncy) + std::uint64_t(cy)) << 32) | id_[i];
    }
    // The keys are distinct (the caller's number is in their low bits), so
    // sorting them directly gives the order; `where` maps a number back to
    // the disc's current index.
    std::vector<std::uint32_t> where(n), order(n);
    for (std::size_t i = 0; i < n; ++i) where[id_[i]] = std::uint32_t(i);
    std::sort(key.begin(), key.end());
    for (std::size_t k = 0; k < n; ++k) order[k] = where[std::uint32_t(key[k])];
    std::vector<double> tmp(n);
    auto permute = [&](double* a) {
      for (std::size_t k = 0; k < n; ++k) tmp[k] = a[order[k]];
      std::copy(tmp.begin(), tmp.end(), a);
    };
    for (double* a : {s.x, s.y, s.vx, s.vy, fx_.data(), fy_.data(), radius_.data(), wall_bottom_.data(),
                      wall_top_.data(), fixed_ix_.data(), fixed_iy_.data()})
      permute(a);
    auto permute_small = [&](auto& a) {
      auto copy = a;
      for (std::size_t k = 0; k < n; ++k) a[k] = copy[order[k]];
    };
    permute_small(species_);
    permute_small(fixed_);
    permute_small(id_);
  }

  // The neighbour list from the positions (x0_, y0_) and the thread ranges.
  void build_list() {
    const std::size_t n = x_.size();
    nl_.build(x0_.data(), y0_.data(), radius_.data(), n, m_.Lx, m_.Ly, opt_.skin);
    nl_.sort_lists(id_.data());
    slot_.resize(n);
    for (std::size_t i = 0; i < n; ++i) slot_[id_[i]] = std::uint32_t(i);
    // Split the discs among threads so that thread t gets the fraction
    // share_[t] of the work: neighbour entries plus a constant for the
    // per-disc update.
    split_.assign(std::size_t(threads_) + 1, n);
    split_[0] = 0;
    const double total = double(nl_.pair_entries()) + kDiscWork * double(n);
    double acc = 0, target = total * share_[0];
    int next = 1;
    for (std::size_t i = 0; i < n && next < threads_; ++i) {
      acc += double(nl_.end(i) - nl_.begin(i)) + kDiscWork;
      // Only after a whole cache line of discs (see CacheAligned).
      if (acc >= target && (i + 1) % kDiscsPerLine == 0) {
        split_[std::size_t(next)] = i + 1;
        target += total * share_[std::size_t(next++)];
      }
    }
    range_work_.assign(std::size_t(threads_), 0.0);
    for (int t = 0; t < threads_; ++t)
      for (std::size_t i = split_[t]; i < split_[t + 1]; ++i)
        range_work_[t] += double(nl_.end(i) - nl_.begin(i)) + kDiscWork;
    // Each thread's inner discs: a run of its range in which every disc's
    // neighbours are the thread's own. The range is a band of columns
    // (sort_spatially), so the discs with neighbours in another range sit
    // at its two ends: the run spans from after the last such disc of the
    // range's first half to before the first one of its second half.
    inner_.assign(std::size_t(threads_), {});
    for (int t = 0; t < threads_; ++t) {
      const std::size_t lo = split_[t], hi = split_[t + 1], mid = lo + (hi - lo) / 2;
      auto outer = [&](std::size_t i) {
        for (const std::uint32_t* p = nl_.begin(i); p != nl_.end(i); ++p)
          if (*p < lo || *p >= hi) return true;
        return false;
      };
      Range& r = inner_[std::size_t(t)];
      r.lo = lo;
      for (std::size_t i = lo; i < mid; ++i)
        if (outer(i)) r.lo = i + 1;
      r.hi = hi;
      for (std::size_t i = hi; i > mid; --i)
        if (outer(i - 1)) r.hi = i - 1;
    }
  }

  // Dynamic load balance, in the manner of LAMMPS's `fix balance ... weight
  // time`: each thread's speed (work per cycle since the last split) sets
  // its share of the next split. On a shared machine one core is often
  // slower than the other; a fixed split would then make the fast thread wait.
  // The split never changes the results: every disc's update and force are
  // computed whole by one thread, in an order fixed by disc numbers.
  void rebalance() {
    const std::size_t nt = std::size_t(threads_);
    std::vector<double> speed(nt, 0.0);
    double sum = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      const Busy& b = busy_[t];
      const std::uint64_t ticks = b.working() - b.working_at_split;
      if (b.steps == 0 || ticks == 0 || range_work_[t] <= 0) return;  // nothing measured yet
      speed[t] = range_work_[t] * double(b.steps) / double(ticks);
      sum += speed[t];
    }
    for (std::size_t t = 0; t < nt; ++t) {
      // Half-way to the measured shares, and no thread below a quarter of an even share.
      share_[t] = std::max(0.25 / double(nt), 0.5 * share_[t] + 0.5 * speed[t] / sum);
      busy_[t].working_at_split = busy_[t].working();
      busy_[t].steps = 0;
    }
    const double total = std::accumulate(share_.begin(), share_.end(), 0.0);
    for (double& f : share_) f /= total;
  }

  void compute_forces_serial() {
    std::vector<Impulse> none;  // no step has applied these forces yet
    for (std::size_t i = 0; i < x_.size(); ++i) force_on(i, current(), none);
  }

  // Force on disc i from its neighbours and the walls, in state s; the wall
  // and fixed-disc forces also go to `impulses`.
  void force_on(std::size_t i, View s, std::vector<Impulse>& impulses) {
    const double* x_ = s.x;
    const double* y_ = s.y;
    const double* vx_ = s.vx;
    const double* vy_ = s.vy;
    const double xi = x_[i], yi = y_[i], vxi = vx_[i], vyi = vy_[i], ri = radius_[i];
    const int si = species_[i];
    const double kn = m_.kn, Lx = m_.Lx;
    double fx = 0, fy = 0;
    for (const std::uint32_t* p = nl_.begin(i); p != nl_.end(i); ++p) {
      const std::uint32_t j = *p;
      const double dx = minimum_image_wrapped(xi - x_[j], Lx);
      const double dy = yi - y_[j];
      const double rc = ri + radius_[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= rc * rc || r2 == 0.0) continue;
      const double r = std::sqrt(r2);
      const double nx = dx / r, ny = dy / r;
      const double vn = (vxi - vx_[j]) * nx + (vyi - vy_[j]) * ny;
      // A fixed disc is an infinite mass: m_eff is the moving partner's mass.
      const double gm = fixed_[j]   ? wall_gm_[si]
                        : fixed_[i] ? wall_gm_[species_[j]]
                                    : pair_gm_[si][species_[j]];
      const double f = normal_force(kn, gm, rc - r, vn);
      fx += f * nx;
      fy += f * ny;
    }
    if (yi < ri) {  // wall y = 0, normal +y
      const double f = normal_force(kn, wall_gm_[si], ri - yi, vyi);
      fy += f;
      impulses.push_back({Impulse::Bottom, std::uint32_t(i), f, 0.0});
    }
    if (yi > m_.Ly - ri) {  // wall y = Ly, normal -y
      const double f = normal_force(kn, wall_gm_[si], yi + ri - m_.Ly, -vyi);
      fy -= f;
      impulses.push_back({Impulse::Top, std::uint32_t(i), f, 0.0});
    }
    fx_[i] = fx;
    fy_[i] = fy;
    if (fixed_[i]) impulses.push_back({Impulse::Fixed, std::uint32_t(i), fx, fy});
  }

  double max_overlap() const override {
    double worst = 0;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      const double ri = radius_[i];
      for (const std::uint32_t* p = nl_.begin(i); p != nl_.end(i); ++p) {
        const std::uint32_t j = *p;
        const double dx = minimum_image_wrapped(x_[i] - x_[j], m_.Lx), dy = y_[i] - y_[j];
        const double d = ri + radius_[j] - std::sqrt(dx * dx + dy * dy);
        if (d > 0) worst = std::max(worst, d / (2.0 * std::min(ri, radius_[j])));
      }
      worst = std::max(worst, (ri - y_[i]) / (2.0 * ri));
      worst = std::max(worst, (y_[i] + ri - m_.Ly) / (2.0 * ri));
    }
    return worst;
  }

  Model m_;
  ReferenceOptions opt_;
  TrayBath bath_;
  Doubles x_, y_, vx_, vy_;      // state at the current step (cm, cm/s)
  Doubles xn_, yn_, vxn_, vyn_;  // the second buffer, written by the next step
  Doubles fx_, fy_, radius_, x0_, y0_;
  Doubles wall_bottom_, wall_top_, fixed_ix_, fixed_iy_;  // impulses (dyn s)
  std::vector<std::uint8_t> species_, fixed_;
  std::vector<std::uint32_t> id_;    // internal index -> the caller's disc number
  std::vector<std::uint32_t> slot_;  // the caller's disc number -> internal index
  double inv_mass_[kSpeciesCount];        // 1/M (1/g)
  double pair_gm_[kSpeciesCount][kSpeciesCount];  // gamma_n m_eff (g/s)
  double wall_gm_[kSpeciesCount];         // same against a wall or fixed disc (g/s)
  NeighborList nl_;
  int threads_ = 1;                  // worker threads actually used
  std::vector<std::size_t> split_;   // thread t owns discs [split_[t], split_[t+1])
  struct Range {
    std::size_t lo = 0, hi = 0;
  };
  std::vector<Range> inner_;         // thread t's inner discs [lo, hi): no neighbour of another thread's
  static constexpr double kDiscWork = 4.0;  // cost of a disc's own update, in neighbour entries (1)
  std::vector<double> share_;        // fraction of the work each thread gets (1)
  std::vector<double> range_work_;   // work of each thread's range per step (neighbour entries)
  struct alignas(64) Busy {          // cache lines of each thread's own
    // Time stamp counter ticks since the backend was made (profile() reads them):
    std::uint64_t first_half = 0, forces = 0;
    std::uint64_t wait = 0;          // at the step barrier, rebuilds excluded
    TickHistogram wait_steps;        // the same, step by step
    std::uint64_t working() const { return first_half + forces; }
    // For rebalance(): ticks working at the last split, and steps since it.
    std::uint64_t working_at_split = 0, steps = 0;
    std::vector<Impulse> impulses;   // of this step's forces so far
  };
  std::vector<Busy> busy_;
  std::uint64_t step_ = 0, diag_step_ = 0;
  std::uint64_t profiled_steps_ = 0, rebuild_ticks_ = 0;  // for profile() (steps, ticks)
  std::uint64_t last_rebuild_ticks_ = 0;                  // written by thread 0 before the barrier after it
  std::unique_ptr<WorkerPool> pool_;  // threads_ - 1 workers, made at the first threaded advance()
};

}  // namespace

std::unique_ptr<Backend> make_reference_backend(const Model& model, const DiscState& init,
                                                const ReferenceOptions& options) {
  return std::make_unique<ReferenceBackend>(model, init, options);
}

}  // namespace trayseg
