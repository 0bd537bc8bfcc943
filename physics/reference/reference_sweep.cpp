// Sweeps: several steps of the reference step (reference_backend.cpp) in
// one pass over the discs, for trays too large for the caches.
//
// One step reads every disc's state, list and forces; on a tray of a
// million discs that is some 300 MB per step, from memory. A step's two
// halves are local in time: B A O A of disc i (its "first half", FH)
// reads only i's own state and force, and the force on i (F) reads the
// first-half states of i's list. The discs are numbered in columns along
// x (sort_spatially), so every list entry lies within reach_ indices of
// its owner around the ring of indices (the periodic seam joins the last
// column to the first). So step l + 1 of disc i can run as soon as step l
// is done within reach_ of i, and a thread can run k steps of its range
// [lo, hi) as one wavefront:
//
//   step 1: FH on [lo, hi),                 F on [lo + R, hi - R)
//   step l: FH on [lo + (l-1) R, hi - (l-1) R), F on [lo + l R, hi - l R)
//
// each step's front trailing the previous one's by R discs, so that the
// discs it reads were written a few columns ago and are still in cache
// (sweep_range). What is left, a wedge around each range's start b,
// FH of step l on [b - (l-1) R, b + (l-1) R) and F on [b - l R, b + l R),
// is done step by step once every thread is through its range
// (sweep_seam): it reads both ranges. Each disc's FH and F compute what the
// one-step pipeline computes from the same inputs, so the bits are the
// same; a sweep meets the other threads twice in k steps.
//
// A list rebuild, called for when a disc has moved skin / 2 since the
// last one, renumbers the discs and so cannot fall inside a sweep: a
// sweep in which some step's first half moved a disc that far is dropped
// and its steps are done again one at a time up to that step's rebuild.
// For that the state at the sweep's start is kept: steps go through three
// buffers (the start's, then the other two in turn), and the start's
// forces are copied as the first step reads them.
#include "physics/reference/reference_impl.hpp"

#include <algorithm>

namespace trayseg {

namespace {
constexpr std::size_t kChunk = 128;  // discs a wavefront advances by (discs)

// The buffer that holds step l's state (l = 1 .. k) of a sweep starting
// from buffer cur; l = 0 is cur itself. Step l reads buffer l - 1 and
// writes buffer l: the start's buffer, then the other two in turn.
int sweep_buffer(int cur, int l) { return l == 0 ? cur : (cur + (l % 2 == 1 ? 1 : 2)) % 3; }
}  // namespace

// Thread t's part of advance(nsteps) in sweeps, from buf.v[0]; returns the
// buffer it ends in (the same on every thread).
int ReferenceBackend::run_sweeps(std::size_t t, std::uint64_t nsteps, const Buffers& buf) {
  Stopwatch clock;
  int cur = 0;
  std::uint64_t done = 0;
  while (done < nsteps) {
    const int k = int(std::min<std::uint64_t>(std::uint64_t(sweep_steps_), nsteps - done));
    int replay = 0;
    if (k >= 2 && sweep_fits_) {
      replay = sweep(t, step_ + done, done > 0, k, buf, cur, clock);
      if (replay == 0) {
        cur = sweep_buffer(cur, k);
        done += std::uint64_t(k);
        continue;
      }
    } else {
      replay = 1;
    }
    for (int s = 0; s < replay; ++s, ++done) {
      const int next = (cur + 1) % 3;
      step(t, step_ + done, done > 0, buf.v[cur], buf.v[next], clock);
      cur = next;
    }
  }
  StepProfile& time = workers_[t].time;
  sync(t);  // the others' last forces read this thread's velocities
  clock.stamp(time.wait);
  final_kick(split_[t], split_[t + 1], buf.v[cur]);
  clock.stamp(time.final_kick);
  return cur;
}

// Steps first .. first + k - 1 as one sweep from buffer cur. Returns 0 if
// they are done, or else the number of steps to do again one at a time
// (the last of them rebuilds the list); the state is then as before.
int ReferenceBackend::sweep(std::size_t t, std::uint64_t first, bool pending, int k, const Buffers& buf, int cur,
                            Stopwatch& clock) {
  Worker& w = workers_[t];
  StepProfile& time = w.time;
  w.moved.assign(std::size_t(k), 0.0);
  w.range_impulses.clear();
  sweep_range(t, k, first, pending, buf, cur);
  clock.stamp(time.sweeps);
  sync(t);
  clock.stamp(time.wait);
  // Cleared only now: the others read this list after the last sweep's
  // second barrier (apply_sweep_impulses), and they have passed this one.
  w.seam_impulses.clear();
  sweep_seam(t, k, first, buf, cur);
  clock.stamp(time.sweeps);
  bool far = false;
  for (double d : w.moved) far = far || d > rebuild_trigger();
  const bool any_far = barrier_ ? barrier_->wait(int(t), far) : far;
  clock.stamp(time.wait);
  // The first step whose first half called for a rebuild, on any thread.
  // Every thread reads the same numbers, so all agree; the others write
  // theirs again only in their next sweep, after the step barriers of the
  // steps done again.
  int rebuild_at = 0;
  for (int l = 0; any_far && l < k && rebuild_at == 0; ++l)
    for (const Worker& o : workers_)
      if (o.moved[std::size_t(l)] > rebuild_trigger()) rebuild_at = l + 1;
  const std::size_t lo = split_[t], hi = split_[t + 1];
  if (rebuild_at > 0) {
    // The state buffer cur is untouched; the forces are restored.
    std::copy(fx_start_.begin() + std::ptrdiff_t(lo), fx_start_.begin() + std::ptrdiff_t(hi), fx_.begin() + std::ptrdiff_t(lo));
    std::copy(fy_start_.begin() + std::ptrdiff_t(lo), fy_start_.begin() + std::ptrdiff_t(hi), fy_.begin() + std::ptrdiff_t(lo));
    ++w.replays;
    // Nobody reads the forces before the next step's barrier: the first
    // half reads its own discs' forces only.
    clock.stamp(time.sweeps);
    return rebuild_at;
  }
  apply_sweep_impulses(t);
  clock.stamp(time.sweeps);
  w.steps += std::uint64_t(k);
  ++w.sweeps;
  return 0;
}

// The wavefront over thread t's range (see the top of the file).
void ReferenceBackend::sweep_range(std::size_t t, int k, std::uint64_t first, bool pending, const Buffers& buf,
                                   int cur) {
  Worker& w = workers_[t];
  const std::size_t lo = split_[t], hi = split_[t + 1], R = reach_;
  auto in = [&](int l) { return buf.v[sweep_buffer(cur, l - 1)]; };
  auto out = [&](int l) { return buf.v[sweep_buffer(cur, l)]; };
  std::size_t fh[kMaxSweepSteps + 1], fh_end[kMaxSweepSteps + 1], f[kMaxSweepSteps + 1], f_end[kMaxSweepSteps + 1];
  for (int l = 1; l <= k; ++l) {
    fh[l] = lo + std::size_t(l - 1) * R;
    fh_end[l] = hi - std::size_t(l - 1) * R;
    f[l] = lo + std::size_t(l) * R;
    f_end[l] = hi - std::size_t(l) * R;
  }
  TrayBath::StepCoefficients coef[kMaxSweepSteps + 1];
  for (int l = 1; l <= k; ++l) coef[l] = bath_.coefficients(first + std::uint64_t(l - 1));
  auto first_half_of = [&](int l, std::size_t a, std::size_t b) {
    const double d = first_half(a, b, first + std::uint64_t(l - 1), coef[l], pending || l > 1, in(l), out(l));
    w.moved[std::size_t(l - 1)] = std::max(w.moved[std::size_t(l - 1)], d);
  };
  for (bool busy = true; busy;) {
    busy = false;
    if (fh[1] < fh_end[1]) {
      busy = true;
      const std::size_t e = std::min(fh[1] + kChunk, fh_end[1]);
      std::copy(fx_.begin() + std::ptrdiff_t(fh[1]), fx_.begin() + std::ptrdiff_t(e), fx_start_.begin() + std::ptrdiff_t(fh[1]));
      std::copy(fy_.begin() + std::ptrdiff_t(fh[1]), fy_.begin() + std::ptrdiff_t(e), fy_start_.begin() + std::ptrdiff_t(fh[1]));
      first_half_of(1, fh[1], e);
      fh[1] = e;
    }
    for (int l = 1; l <= k; ++l) {
      // F of step l needs its first half within R of the disc.
      const std::size_t lim = fh[l] == fh_end[l] ? f_end[l] : std::min(f_end[l], fh[l] > R ? fh[l] - R : 0);
      if (lim > f[l]) {
        forces(f[l], lim, out(l), w.range_impulses);
        f[l] = lim;
        busy = true;
      }
      // The first half of step l + 1 needs the disc's own force of step l.
      if (l < k && std::min(fh_end[l + 1], f[l]) > fh[l + 1]) {
        const std::size_t e = std::min(fh_end[l + 1], f[l]);
        first_half_of(l + 1, fh[l + 1], e);
        fh[l + 1] = e;
        busy = true;
      }
    }
  }
}

// The wedge around the start b of thread t's range, step by step: the
// first half of step l on [b - (l-1) R, b + (l-1) R) and its forces on
// [b - l R, b + l R), around the ring of indices.
void ReferenceBackend::sweep_seam(std::size_t t, int k, std::uint64_t first, const Buffers& buf, int cur) {
  Worker& w = workers_[t];
  const std::size_t n = x_.size(), b = split_[t], R = reach_;
  auto in = [&](int l) { return buf.v[sweep_buffer(cur, l - 1)]; };
  auto out = [&](int l) { return buf.v[sweep_buffer(cur, l)]; };
  // fn on the ring interval [b - h, b + h) as at most two index ranges.
  auto around = [&](std::size_t h, auto&& fn) {
    if (h == 0) return;
    if (b >= h) {
      fn(b - h, b + h);
    } else {
      fn(n - (h - b), n);
      fn(0, b + h);
    }
  };
  for (int l = 1; l <= k; ++l) {
    if (l > 1) {
      // Never the first step of a block: the previous kick is pending.
      around(std::size_t(l - 1) * R, [&](std::size_t a, std::size_t e) {
        const double d = first_half(a, e, first + std::uint64_t(l - 1), true, in(l), out(l));
        w.moved[std::size_t(l - 1)] = std::max(w.moved[std::size_t(l - 1)], d);
      });
    }
    around(std::size_t(l) * R, [&](std::size_t a, std::size_t e) { forces(a, e, out(l), w.seam_impulses); });
  }
}

// Adds a finished sweep's wall and held-disc impulses of thread t's discs:
// those of its range, then those of the wedges at both ends of it, so that
// each disc's impulses are added in step order (a disc's steps in the
// range come before its steps in a wedge).
void ReferenceBackend::apply_sweep_impulses(std::size_t t) {
  Worker& w = workers_[t];
  add_impulses(w.range_impulses);
  const std::size_t lo = split_[t], hi = split_[t + 1], nt = std::size_t(threads_);
  auto own = [&](std::vector<Impulse>& list) {
    for (const Impulse& p : list)
      if (p.disc >= lo && p.disc < hi) w.impulses.push_back(p);
  };
  own(workers_[t].seam_impulses);
  if (nt > 1) own(workers_[(t + 1) % nt].seam_impulses);
  add_impulses(w.impulses);
}

SweepCounts ReferenceBackend::sweep_counts() const {
  return {workers_[0].sweeps, workers_[0].replays};  // every thread takes part in each
}

SweepCounts sweep_counts(const Backend& backend) {
  const auto* r = dynamic_cast<const ReferenceBackend*>(&backend);
  return r ? r->sweep_counts() : SweepCounts{};
}

}  // namespace trayseg
