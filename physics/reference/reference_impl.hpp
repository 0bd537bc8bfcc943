// The reference backend's class, for the reference's own sources:
// reference_backend.cpp (the step), reference_lists.cpp (renumbering, the
// neighbour list and the thread split) and reference_state.cpp (reading,
// checkpoints, diagnostics). Others make one with make_reference_backend().
#pragma once

#include "physics/backend.hpp"
#include "physics/model/tray_bath.hpp"
#include "physics/reference/neighbor_list.hpp"
#include "physics/reference/reference_backend.hpp"
#include "physics/reference/step_profile.hpp"
#include "physics/reference/threads.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace trayseg {

using Doubles = std::vector<double, CacheAligned<double>>;
constexpr std::size_t kDiscsPerLine = kCacheLine / sizeof(double);
constexpr int kMaxSweepSteps = 16;  // the most steps per sweep (ReferenceOptions::sweep_steps) (steps)

class ReferenceBackend final : public Backend {
 public:
  ReferenceBackend(const Model& m, const DiscState& init, const ReferenceOptions& opt);

  std::string name() const override { return "reference"; }
  int threads() const override { return threads_; }
  std::uint64_t step_count() const override { return step_; }
  const Model& model() const override { return m_; }
  void set_fixed(std::size_t disc, bool f) override;
  void read_state(DiscState& out) const override;
  void advance(std::uint64_t nsteps) override;
  std::vector<PhaseTime> profile() const override;
  std::vector<std::uint8_t> save() const override;
  void restore(const std::vector<std::uint8_t>& blob) override;
  Diagnostics take_diagnostics() override;
  double max_overlap() const override;
  SweepCounts sweep_counts() const;

 private:
  // One buffer of positions and velocities.
  struct View {
    double *x, *y, *vx, *vy;
  };
  static View view(Doubles& x, Doubles& y, Doubles& vx, Doubles& vy) {
    return {x.data(), y.data(), vx.data(), vy.data()};
  }
  View current() { return view(x_, y_, vx_, vy_); }
  double rebuild_trigger() const { return 0.25 * opt_.skin * opt_.skin; }  // (skin/2)^2 (cm^2)

  // Wall and fixed-disc forces of one step (dyn), kept until the step's
  // forces are final and then added to the impulses as f dt: forces that
  // are computed again after a rebuild must not count twice.
  struct Impulse {
    enum Kind : std::uint32_t { Bottom, Top, Fixed } kind;
    std::uint32_t disc;
    double fx, fy;  // Bottom, Top: fx is the wall's force on the disc along its normal
  };

  // The step (reference_backend.cpp).
  void start_pool();
  void run_block(std::size_t t, std::uint64_t nsteps, View a, View b);
  void step(std::size_t t, std::uint64_t k, bool pending, View in, View out, Stopwatch& clock);
  void rebuild_together(std::size_t t, View s);
  SpinBarrier::Arrival arrive(std::size_t t, bool flag);
  bool depart(std::size_t t, SpinBarrier::Arrival a);
  void sync(std::size_t t);
  double first_half(std::size_t lo, std::size_t hi, std::uint64_t step, bool pending, View in, View out);
  double first_half(std::size_t lo, std::size_t hi, std::uint64_t step, const TrayBath::StepCoefficients& k,
                    bool pending, View in, View out);
  void forces(std::size_t lo, std::size_t hi, View s, std::vector<Impulse>& out);
  void forces_one_loop(std::size_t lo, std::size_t hi, View s, std::vector<Impulse>& out);
  void force_on(std::size_t i, View s, std::vector<Impulse>& impulses);
  struct ContactLaw;
  ContactLaw contact_law(View s) const;
  void add_impulses(std::vector<Impulse>& list);
  void final_kick(std::size_t lo, std::size_t hi, View s);
  void compute_forces_serial();

  // Sweeps of several steps (reference_sweep.cpp).
  struct Buffers {
    View v[3];
  };
  int run_sweeps(std::size_t t, std::uint64_t nsteps, const Buffers& buf);
  int sweep(std::size_t t, std::uint64_t first, bool pending, int k, const Buffers& buf, int cur, Stopwatch& clock);
  void sweep_range(std::size_t t, int k, std::uint64_t first, bool pending, const Buffers& buf, int cur);
  void sweep_seam(std::size_t t, int k, std::uint64_t first, const Buffers& buf, int cur);
  void apply_sweep_impulses(std::size_t t);

  // The list and the thread split (reference_lists.cpp).
  void rebuild(View s);
  void sort_spatially(View s);
  void build_list();
  void rebalance();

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
  bool one_loop_ = false;            // forces by forces_one_loop (ReferenceOptions::one_loop_from)
  int sweep_steps_ = 1;              // steps per sweep (ReferenceOptions::sweep_steps); 1: no sweeps
  std::size_t reach_ = 0;            // the farthest list entry from its owner, around the ring of indices (discs)
  bool sweep_fits_ = false;          // every thread's range is at least 2 sweep_steps_ reach_ long
  int cur_ = 0;                      // the buffer run_sweeps left the state in
  Doubles xm_, ym_, vxm_, vym_;      // the third buffer of sweeps
  Doubles fx_start_, fy_start_;      // the forces at a sweep's start, for doing it again step by step (dyn)
  std::vector<std::size_t> split_;   // thread t owns discs [split_[t], split_[t+1])
  struct Range {
    std::size_t lo = 0, hi = 0;
  };
  std::vector<Range> inner_;         // thread t's inner discs [lo, hi): no neighbour of another thread's
  static constexpr double kDiscWork = 4.0;  // cost of a disc's own update, in neighbour entries (1)
  std::vector<double> share_;        // fraction of the work each thread gets (1)
  std::vector<double> range_work_;   // work of each thread's range per step (neighbour entries)
  struct alignas(kCacheLine) Worker {  // cache lines of each thread's own
    StepProfile time;                // where its steps went (ticks), for profile() and rebalance()
    // For rebalance(): ticks working at the last split, and steps since it.
    std::uint64_t working_at_split = 0, steps = 0;
    std::vector<Impulse> impulses;   // of this step's forces so far
    // A sweep's impulses of the forces on its range (in step order per
    // disc) and of those around the start of its range (sweep_seam), and
    // the largest squared displacement of each of the sweep's steps (cm^2).
    std::vector<Impulse> range_impulses, seam_impulses;
    std::vector<double> moved;
    std::uint64_t sweeps = 0, replays = 0;  // sweeps done, and done again step by step
  };
  std::vector<Worker> workers_;
  std::uint64_t step_ = 0, diag_step_ = 0;
  std::uint64_t profiled_steps_ = 0;      // steps since the backend was made, for profile() (steps)
  std::uint64_t last_rebuild_ticks_ = 0;  // written by thread 0 before the barrier after it (ticks)
  std::unique_ptr<WorkerPool> pool_;      // threads_ - 1 workers, made at the first threaded advance()
  std::unique_ptr<SpinBarrier> barrier_;  // the step barrier, made with them; none on one thread
};

}  // namespace trayseg
