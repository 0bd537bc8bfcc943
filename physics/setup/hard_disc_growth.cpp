// Stage 2 of pack_discs: hard-disc growth (see hard_disc_growth.hpp).
#include "physics/setup/hard_disc_growth.hpp"

#include "physics/model/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trayseg::packing_detail {
namespace {

// Lubachevsky-Stillinger growth (Lubachevsky & Stillinger, J. Stat. Phys. 60,
// 561, 1990; Donev, Torquato & Stillinger, J. Comput. Phys. 202, 737, 2005):
// event-driven molecular dynamics of hard discs whose radii grow linearly in
// time, r_i(t) = s(t) r_i(1), s(t) = s_base + g t. Unit masses; collisions
// are elastic relative to the growing surfaces, and after every block of
// events the velocities are rescaled to kinetic temperature 1 (growth heats
// the discs). Overlaps never occur (up to rounding, far below the gap
// margin), so growth is not held back by the closest pair as in Monte Carlo
// compression, and the discs keep rearranging all the way.
//
// Between blocks, swap moves exchange the positions of two discs of
// different diameter chosen at random anywhere on the tray, accepted when
// neither overlaps at its new place (swap Monte Carlo, Grigera & Parisi,
// PRE 63, 045102, 2001). This is what lets a small disc caught in a patch of
// big discs trade places with a big disc among small ones.
class EventPacker {
 public:
  EventPacker(const PackingRequest& q, const std::vector<double>& r_final)
      : rq_(q), n_(q.diameter.size()), r_(r_final) {
    double rmax = 0;
    for (double r : r_) rmax = std::max(rmax, r);
    // Cells at least one disc diameter at full size: discs in cells that are
    // not neighbours cannot touch. With fewer than 3 columns the stencil
    // would see a column twice: then use one column.
    ncx_ = std::max(1, int(std::floor(q.Lx / (2 * rmax))));
    if (ncx_ < 3) ncx_ = 1;
    ncy_ = std::max(1, int(std::floor(q.Ly / (2 * rmax))));
    cw_ = q.Lx / ncx_;
    ch_ = q.Ly / ncy_;
    x_.resize(n_); y_.resize(n_); vx_.assign(n_, 0); vy_.assign(n_, 0); tl_.assign(n_, 0);
    ver_.assign(n_, 0); cell_of_.assign(n_, 0);
    cells_.assign(std::size_t(ncx_) * ncy_, {});
    for (std::size_t i = 1; i < n_ && !polydisperse_; ++i) polydisperse_ = r_[i] != r_[0];
  }

  struct Outcome {
    bool reached = false;  // s = 1 reached without overlap
    double s = 0;          // largest radius scale reached (1)
    std::uint64_t events = 0;
  };

  // Random sequential addition at radius scale s0 (area fraction 0.4, or
  // less if that cannot be placed), then growth to s = 1 or until jammed.
  // out.s = 0 if no random start could be placed.
  Outcome run(double phi_final, const CounterRng& rng) {
    Outcome out;
    double s0 = std::min(1.0, std::sqrt(kStartFraction / phi_final));
    bool placed = false;
    for (int attempt = 0; attempt < 20 && !placed; ++attempt, s0 *= 0.9) placed = place(s0, rng);
    if (!placed) return out;
    for (std::size_t i = 0; i < n_; ++i) {
      const Pair2 g = rng.pair(kVelocityCounter, std::uint32_t(i), NoiseStream::InitPlacement,
                               NoiseDistribution::Gaussian);
      vx_[i] = g.x; vy_[i] = g.y;
    }
    const std::uint64_t budget = kEventsPerDisc * n_, block = kBlockEventsPerDisc * n_;
    for (std::uint64_t b = 0;; ++b) {
      synchronise();
      rescale_temperature();
      const double phi = phi_final * sb_ * sb_;
      g_ = phi < kSlowFrom ? kFastGrowth : kSlowGrowth;
      if (polydisperse_) swap_sweep(rng, b);
      predict_all();
      const double t_end = (1.0 - sb_) / g_;
      virial_ = 0;
      const bool done = advance_to(t_end, block);
      if (done) {
        out.reached = true;
        t_ = t_end;
        synchronise();
        sb_ = 1.0;
        break;
      }
      // Reduced pressure Z = PA/(N kT) = 1 + sum(r_ij . dp_ij) / (2 N kT dt).
      const double Z = 1 + virial_ / (2.0 * double(n_) * kinetic() * std::max(t_, 1e-300));
      if (events_ >= budget || Z > kJammedPressure) {
        synchronise();
        break;
      }
    }
    out.s = sb_;
    out.events = events_;
    return out;
  }

  // Centres in [0, Lx) x band.
  void positions(std::vector<double>& x, std::vector<double>& y) const {
    x.resize(n_); y.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      double xi = std::fmod(x_[i], rq_.Lx);
      if (xi < 0) xi += rq_.Lx;
      if (xi >= rq_.Lx) xi -= rq_.Lx;
      x[i] = xi; y[i] = y_[i];
    }
  }

 private:
  // Schedule (time unit: kT = 1 with unit masses, so thermal speeds ~ 1 cm per
  // unit; g in radius scale per unit time). Fast growth through the fluid,
  // then 10 times slower from area fraction 0.70 on, where the big discs
  // start to order: compressing faster there leaves a jammed glass.
  static constexpr double kStartFraction = 0.40;   // area fraction of the random start (1)
  static constexpr double kSlowFrom = 0.70;        // area fraction where growth slows down (1)
  static constexpr double kFastGrowth = 1e-2;      // ds/dt below kSlowFrom (1 per time unit)
  static constexpr double kSlowGrowth = 1e-3;      // ds/dt above kSlowFrom (1 per time unit)
  static constexpr std::uint64_t kEventsPerDisc = 10000;     // event budget per disc (1)
  static constexpr std::uint64_t kBlockEventsPerDisc = 20;   // events per disc between thermostat/swaps (1)
  static constexpr std::uint64_t kSwapsPerDisc = 50;         // swap attempts per disc per block (1)
  static constexpr double kJammedPressure = 3000;  // reduced pressure Z at which growth is given up (1)
  // Counters of the InitPlacement stream used here (the soft stage uses 0).
  static constexpr std::uint64_t kPlaceCounter = std::uint64_t(1) << 32;
  static constexpr std::uint64_t kVelocityCounter = std::uint64_t(2) << 32;
  static constexpr std::uint64_t kSwapCounter = std::uint64_t(3) << 32;

  struct Event {
    double t;
    std::uint32_t i;
    std::int32_t j;  // partner >= 0, or kWallLow, kWallHigh, kCellX, kCellY, kNone
    std::uint32_t vi, vj;
  };
  static constexpr std::int32_t kWallLow = -1, kWallHigh = -2, kCellX = -3, kCellY = -4, kNone = -5;
  // Min-heap order; ties broken by indices so that the run is reproducible.
  struct Later {
    bool operator()(const Event& a, const Event& b) const {
      if (a.t != b.t) return a.t > b.t;
      if (a.i != b.i) return a.i > b.i;
      return a.j > b.j;
    }
  };

  const PackingRequest& rq_;
  std::size_t n_;
  std::vector<double> r_;                 // radii at s = 1 (cm)
  std::vector<double> x_, y_, vx_, vy_, tl_;  // position at time tl_ (cm), velocity
  std::vector<std::uint32_t> ver_;        // bumped when a disc's trajectory changes
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::vector<std::uint32_t>> cells_;
  int ncx_ = 1, ncy_ = 1;
  double cw_ = 1, ch_ = 1;
  double sb_ = 1, g_ = 0, t_ = 0;         // s(t) = sb_ + g_ t
  double virial_ = 0;
  std::uint64_t events_ = 0;
  bool polydisperse_ = false;
  std::vector<Event> heap_;

  double s() const { return sb_ + g_ * t_; }

  std::uint32_t cell_at(double x, double y) const {
    const int cx = std::min(ncx_ - 1, std::max(0, int(x / cw_)));
    const int cy = std::min(ncy_ - 1, std::max(0, int(y / ch_)));
    return std::uint32_t(cy * ncx_ + cx);
  }
  void cell_add(std::uint32_t i, std::uint32_t c) { cell_of_[i] = c; cells_[c].push_back(i); }
  void cell_remove(std::uint32_t i) {
    auto& v = cells_[cell_of_[i]];
    *std::find(v.begin(), v.end(), i) = v.back();
    v.pop_back();
  }

  // Calls f(j) for every disc j in the 3 x 3 cells around cell c.
  template <class F>
  void for_neighbours(std::uint32_t c, F&& f) const {
    const int cx = int(c) % ncx_, cy = int(c) / ncx_;
    const int dx_lo = ncx_ == 1 ? 0 : -1, dx_hi = ncx_ == 1 ? 0 : 1;
    for (int dy = -1; dy <= 1; ++dy) {
      const int yy = cy + dy;
      if (yy < 0 || yy >= ncy_) continue;
      for (int dx = dx_lo; dx <= dx_hi; ++dx) {
        const int xx = (cx + dx + ncx_) % ncx_;
        for (std::uint32_t j : cells_[std::size_t(yy) * ncx_ + xx]) f(j);
      }
    }
  }

  // Whether disc i fits at (x, y) at the current scale, ignoring disc skip.
  // Needs all discs synchronised (tl_ = t_).
  bool fits(std::uint32_t i, double x, double y, std::uint32_t skip) const {
    const double sc = s(), ri = sc * r_[i];
    if (y - ri < rq_.ylo[i] || y + ri > rq_.yhi[i]) return false;
    const std::uint32_t c = cell_at(x, y);
    const int cx = int(c) % ncx_, cy = int(c) / ncx_;
    const int dx_lo = ncx_ == 1 ? 0 : -1, dx_hi = ncx_ == 1 ? 0 : 1;
    for (int dyc = -1; dyc <= 1; ++dyc) {
      const int yy = cy + dyc;
      if (yy < 0 || yy >= ncy_) continue;
      for (int dxc = dx_lo; dxc <= dx_hi; ++dxc) {
        const int xx = (cx + dxc + ncx_) % ncx_;
        for (std::uint32_t j : cells_[std::size_t(yy) * ncx_ + xx]) {
          if (j == i || j == skip) continue;
          const double dx = minimum_image_wrapped(x - x_[j], rq_.Lx), dy = y - y_[j], rc = ri + sc * r_[j];
          if (dx * dx + dy * dy < rc * rc) return false;
        }
      }
    }
    return true;
  }

  bool place(double s0, const CounterRng& rng) {
    sb_ = s0; g_ = 0; t_ = 0;
    for (auto& c : cells_) c.clear();
    constexpr std::uint64_t kTries = 20000;
    for (std::size_t i = 0; i < n_; ++i) {
      const double ri = s0 * r_[i], lo = rq_.ylo[i] + ri, hi = rq_.yhi[i] - ri;
      if (hi < lo) return false;
      bool ok = false;
      for (std::uint64_t k = 0; k < kTries && !ok; ++k) {
        const Pair2 u = rng.uniform01(kPlaceCounter + k, std::uint32_t(i), NoiseStream::InitPlacement);
        double xi = u.x * rq_.Lx;
        if (xi >= rq_.Lx) xi -= rq_.Lx;
        const double yi = lo + u.y * (hi - lo);
        if (fits(std::uint32_t(i), xi, yi, std::uint32_t(i))) {
          x_[i] = xi; y_[i] = yi; tl_[i] = 0;
          cell_add(std::uint32_t(i), cell_at(xi, yi));
          ok = true;
        }
      }
      if (!ok) return false;
    }
    return true;
  }

  void advance(std::uint32_t i) {
    const double dt = t_ - tl_[i];
    x_[i] += vx_[i] * dt; y_[i] += vy_[i] * dt; tl_[i] = t_;
  }

  void synchronise() {
    for (std::uint32_t i = 0; i < n_; ++i) advance(i);
    sb_ = s();
    t_ = 0;
    std::fill(tl_.begin(), tl_.end(), 0.0);
  }

  double kinetic() const {
    double k = 0;
    for (std::size_t i = 0; i < n_; ++i) k += 0.5 * (vx_[i] * vx_[i] + vy_[i] * vy_[i]);
    return k / double(n_);
  }

  void rescale_temperature() {
    const double k = kinetic();
    if (!(k > 0)) return;
    const double f = std::sqrt(1.0 / k);
    for (std::size_t i = 0; i < n_; ++i) { vx_[i] *= f; vy_[i] *= f; }
  }

  // Smallest tau >= 0 with |dr + dv tau| = s0 + sp tau (contact of two growing
  // discs, s0 = sum of radii now, sp = its growth speed); infinity if never.
  static double contact_time(double dx, double dy, double dvx, double dvy, double s0, double sp) {
    const double a = dvx * dvx + dvy * dvy - sp * sp;
    const double b = dx * dvx + dy * dvy - s0 * sp;
    const double c = dx * dx + dy * dy - s0 * s0;
    if (c > 0) {
      if (b >= 0 && a >= 0) return kInf;
      const double D = b * b - a * c;
      if (D < 0) return kInf;
      return c / (-b + std::sqrt(D));
    }
    // Touching within rounding: collide now if closing, else when the
    // growth catches up again.
    if (b < 0) return 0;
    if (a < 0) {
      const double D = b * b - a * c;
      return D < 0 ? kInf : (-b - std::sqrt(D)) / a;
    }
    return kInf;
  }
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  void push(const Event& e) { heap_.push_back(e); std::push_heap(heap_.begin(), heap_.end(), Later()); }

  // Next event of disc i (collision, wall, cell crossing) from now on.
  void predict(std::uint32_t i) {
    advance(i);
    Event best{kInf, i, kNone, ver_[i], 0};
    const double sc = s();
    for_neighbours(cell_of_[i], [&](std::uint32_t j) {
      if (j == i) return;
      const double dtj = t_ - tl_[j];
      const double dx = minimum_image_wrapped(x_[i] - (x_[j] + vx_[j] * dtj), rq_.Lx);
      const double dy = y_[i] - (y_[j] + vy_[j] * dtj);
      const double R = r_[i] + r_[j];
      const double tau = contact_time(dx, dy, vx_[i] - vx_[j], vy_[i] - vy_[j], sc * R, g_ * R);
      if (t_ + tau < best.t) { best.t = t_ + tau; best.j = std::int32_t(j); best.vj = ver_[j]; }
    });
    const double ri = sc * r_[i], sp = g_ * r_[i];
    if (-vy_[i] + sp > 0) {
      const double tau = std::max(0.0, (y_[i] - rq_.ylo[i] - ri) / (-vy_[i] + sp));
      if (t_ + tau < best.t) { best.t = t_ + tau; best.j = kWallLow; }
    }
    if (vy_[i] + sp > 0) {
      const double tau = std::max(0.0, (rq_.yhi[i] - y_[i] - ri) / (vy_[i] + sp));
      if (t_ + tau < best.t) { best.t = t_ + tau; best.j = kWallHigh; }
    }
    const int cx = int(cell_of_[i]) % ncx_, cy = int(cell_of_[i]) / ncx_;
    if (vx_[i] != 0) {  // with one column this is the wrap at x = 0, Lx
      const double edge = vx_[i] > 0 ? (cx + 1) * cw_ : cx * cw_;
      const double tau = std::max(0.0, (edge - x_[i]) / vx_[i]);
      if (t_ + tau < best.t) { best.t = t_ + tau; best.j = kCellX; }
    }
    if ((vy_[i] > 0 && cy + 1 < ncy_) || (vy_[i] < 0 && cy > 0)) {
      const double edge = vy_[i] > 0 ? (cy + 1) * ch_ : cy * ch_;
      const double tau = std::max(0.0, (edge - y_[i]) / vy_[i]);
      if (t_ + tau < best.t) { best.t = t_ + tau; best.j = kCellY; }
    }
    if (best.t < kInf) push(best);
  }

  void predict_all() {
    heap_.clear();
    for (std::uint32_t i = 0; i < n_; ++i) { ++ver_[i]; predict(i); }
  }

  // Processes events up to time t_end; false if the block's event budget ran
  // out first. An event is stale when a disc's trajectory changed after it
  // was predicted; a stale partner only means disc i must look again.
  bool advance_to(double t_end, std::uint64_t budget) {
    const std::uint64_t e0 = events_;
    while (!heap_.empty()) {
      if (heap_.front().t > t_end) break;
      std::pop_heap(heap_.begin(), heap_.end(), Later());
      const Event e = heap_.back();
      heap_.pop_back();
      if (e.vi != ver_[e.i]) continue;
      t_ = e.t;
      const std::uint32_t i = e.i;
      if (e.j >= 0 && e.vj != ver_[std::uint32_t(e.j)]) { predict(i); continue; }
      ++events_;
      if (e.j >= 0) {
        const std::uint32_t j = std::uint32_t(e.j);
        advance(i); advance(j);
        const double dx = minimum_image_wrapped(x_[i] - x_[j], rq_.Lx), dy = y_[i] - y_[j];
        const double d = std::sqrt(dx * dx + dy * dy), nx = dx / d, ny = dy / d;
        const double sp = g_ * (r_[i] + r_[j]);
        // Normal relative velocity u (> sp: separating faster than the
        // surfaces grow). Elastic in the frame of the growing surfaces.
        const double u = (vx_[i] - vx_[j]) * nx + (vy_[i] - vy_[j]) * ny;
        const double un = std::max(2 * sp - u, sp * (1 + 1e-9) + 1e-12);
        const double dp = 0.5 * (un - u);  // impulse on i (unit masses)
        vx_[i] += dp * nx; vy_[i] += dp * ny;
        vx_[j] -= dp * nx; vy_[j] -= dp * ny;
        virial_ += dp * d;
        ++ver_[i]; ++ver_[j];
        predict(i); predict(j);
      } else if (e.j == kWallLow || e.j == kWallHigh) {
        advance(i);
        const double sp = g_ * r_[i];
        const double toward = e.j == kWallLow ? -vy_[i] : vy_[i];
        const double away = std::max(toward + 2 * sp, sp * (1 + 1e-9) + 1e-12);
        vy_[i] = e.j == kWallLow ? away : -away;
        ++ver_[i];
        predict(i);
      } else {
        advance(i);
        cell_remove(i);
        int cx = int(cell_of_[i]) % ncx_, cy = int(cell_of_[i]) / ncx_;
        if (e.j == kCellX) {
          cx += vx_[i] > 0 ? 1 : -1;
          if (cx >= ncx_) { cx = 0; x_[i] -= rq_.Lx; }
          if (cx < 0) { cx = ncx_ - 1; x_[i] += rq_.Lx; }
        } else {
          cy += vy_[i] > 0 ? 1 : -1;
        }
        cell_add(i, std::uint32_t(cy * ncx_ + cx));
        ++ver_[i];
        predict(i);
      }
      if (events_ - e0 >= budget) return false;
    }
    t_ = t_end;
    return true;
  }

  // Swap moves, with all discs synchronised.
  void swap_sweep(const CounterRng& rng, std::uint64_t block) {
    const std::uint64_t attempts = kSwapsPerDisc * n_;
    for (std::uint64_t a = 0; a < attempts; ++a) {
      const auto w = rng.raw(kSwapCounter + block, std::uint32_t(a), NoiseStream::InitPlacement);
      std::uint32_t i = std::uint32_t(w.v[0] % n_), j = std::uint32_t(w.v[1] % n_);
      if (r_[i] == r_[j]) continue;
      if (r_[i] < r_[j]) std::swap(i, j);  // the larger disc is the likelier misfit: test it first
      if (!fits(i, x_[j], y_[j], j) || !fits(j, x_[i], y_[i], i)) continue;
      std::swap(x_[i], x_[j]); std::swap(y_[i], y_[j]);
      cell_remove(i); cell_remove(j);
      cell_add(i, cell_at(x_[i], y_[i]));
      cell_add(j, cell_at(x_[j], y_[j]));
    }
  }
};

}  // namespace

HardDiscGrowth grow_hard_discs(const PackingRequest& rq, const std::vector<double>& r_final, double phi_final,
                               const CounterRng& rng) {
  EventPacker ep(rq, r_final);
  const EventPacker::Outcome o = ep.run(phi_final, rng);
  HardDiscGrowth g;
  g.reached = o.reached;
  g.s = o.s;
  g.events = o.events;
  ep.positions(g.x, g.y);
  return g;
}

}  // namespace trayseg::packing_detail
