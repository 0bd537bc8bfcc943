// The reference backend's neighbour list and thread split: renumbering the
// discs into bands along x, building the list, splitting the discs among
// threads by their measured speed. Done at rebuilds only (once a disc has
// moved half the skin), by one thread while the others wait.
#include "physics/reference/reference_impl.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace trayseg {

// Wraps x into [0, Lx), renumbers the discs and builds the list from state s.
void ReferenceBackend::rebuild(View s) {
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
void ReferenceBackend::sort_spatially(View s) {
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
void ReferenceBackend::build_list() {
  const std::size_t n = x_.size();
  nl_.build(x0_.data(), y0_.data(), radius_.data(), n, m_.Lx, m_.Ly, opt_.skin);
  nl_.sort_lists(id_.data());
  if (one_loop_) nl_.index_owners();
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
  // The farthest list entry from its owner around the ring of indices
  // (the sweeps' reach), and whether every range is long enough to sweep.
  reach_ = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (const std::uint32_t* p = nl_.begin(i); p != nl_.end(i); ++p) {
      const std::size_t d = *p > i ? *p - i : i - *p;
      reach_ = std::max(reach_, std::min(d, n - d));
    }
  sweep_fits_ = sweep_steps_ > 1;
  for (int t = 0; t < threads_; ++t)
    sweep_fits_ = sweep_fits_ && split_[t + 1] - split_[t] >= 2 * std::size_t(sweep_steps_) * reach_;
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
void ReferenceBackend::rebalance() {
  const std::size_t nt = std::size_t(threads_);
  std::vector<double> speed(nt, 0.0);
  double sum = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const Worker& b = workers_[t];
    const std::uint64_t ticks = b.time.working() - b.working_at_split;
    if (b.steps == 0 || ticks == 0 || range_work_[t] <= 0) return;  // nothing measured yet
    speed[t] = range_work_[t] * double(b.steps) / double(ticks);
    sum += speed[t];
  }
  for (std::size_t t = 0; t < nt; ++t) {
    // Half-way to the measured shares, and no thread below a quarter of an even share.
    share_[t] = std::max(0.25 / double(nt), 0.5 * share_[t] + 0.5 * speed[t] / sum);
    workers_[t].working_at_split = workers_[t].time.working();
    workers_[t].steps = 0;
  }
  const double total = std::accumulate(share_.begin(), share_.end(), 0.0);
  for (double& f : share_) f /= total;
}

}  // namespace trayseg
