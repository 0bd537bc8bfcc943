// The one simulation loop. Every command builds its backend with
// make_backend (backend_factory.hpp) and advances it through a Simulation,
// which owns what every run needs: the conversion of simulated time to
// steps, the failure guard (guard.hpp) with one message for every command,
// signals, the progress line, and the observers a command attaches to
// write its outputs (dump, series, video, checkpoints, a study's sampler).
// No command calls Backend::advance itself.
//
// A run_until(target) advances in chunks of about 0.2 s of wall time (so a
// signal is answered and the progress line stays live) and stops early at
// every step an observer samples. The state is read and checked by the
// guard at every sample, every `guard_every` steps (a fixed grid of steps,
// so a blow-up is found at the same step however the run is chunked, split
// or resumed) and at the target. Chunk ends between those are not checked;
// a signal is, before the Interrupted outcome returns, so a checkpoint
// written then holds a state that passed the guard.
#pragma once

#include "app/driver/guard.hpp"
#include "app/driver/progress.hpp"
#include "physics/backend.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trayseg {

constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();

// The one conversion of simulated time to steps: the nearest whole number
// of steps of dt (s). Throws std::invalid_argument for a negative, non-finite
// or too large count.
std::uint64_t steps_of(double seconds, double dt);

// Sample steps at a fixed interval of simulated time, on an exact grid:
// sample k falls on step round(k * interval / dt), k = 0, 1, 2, ..., so the
// k-th sample is within dt/2 of k * interval however many there are (a
// fixed number of steps between samples would drift when the interval is
// not a whole number of steps: 0.1 s at dt = 6e-6 s is 16666.7 steps).
class Cadence {
 public:
  Cadence() = default;  // never
  Cadence(double interval, double dt);  // interval >= dt (s)
  static Cadence every_steps(std::uint64_t steps);
  // The first sample step after `step`, or kNever.
  std::uint64_t next_after(std::uint64_t step) const;
  bool due(std::uint64_t step) const;
  bool active() const { return ratio_ > 0; }
  double steps_per_sample() const { return ratio_; }  // interval / dt (steps)

 private:
  std::uint64_t step_of(std::uint64_t k) const;  // the step of sample k
  double ratio_ = 0;  // interval / dt (steps); 0 = never
};

// What an observer sees at a stop.
struct Frame {
  std::uint64_t step = 0;
  double time = 0;                           // step * dt (s)
  const DiscState* state = nullptr;          // positions and velocities at `step` (caller's numbering)
  const Diagnostics* diagnostics = nullptr;  // taken at this step (see Observer), or null
  bool first = false;                        // the state a run starts from (Simulation::start)
  bool last = false;                         // the target of the run_until that stopped here
};

class Observer {
 public:
  virtual ~Observer() = default;
  // The first step after `step` at which it samples (kNever: none).
  virtual std::uint64_t next_sample(std::uint64_t step) const = 0;
  // It also samples at the target of a run_until (series and dumps end there).
  virtual bool samples_at_end() const { return false; }
  // It reads Diagnostics at its samples: the Simulation then takes them at
  // those steps, over the interval since they were last taken.
  virtual bool wants_diagnostics() const { return false; }
  // At each of its sample steps (and at Simulation::start), after the guard passed.
  virtual void sample(const Frame& frame) = 0;
  // At every stop whose state passed the guard, after the samples.
  virtual void checked(const Frame&) {}
};

// How a run_until ended.
struct Outcome {
  enum class Status { Completed, Stopped, Interrupted, Error };
  Status status = Status::Completed;
  std::uint64_t step = 0;          // where the loop stopped
  double time = 0;                 // (s)
  std::string message;             // Stopped, Error: the text every command prints after "error: "
  std::optional<GuardTrip> trip;   // Stopped: what the guard found
  int signal = 0;                  // Interrupted: the signal number

  bool ok() const { return status == Status::Completed; }
  // 0 completed, 1 stopped by the guard or an error, 128 + signal.
  int exit_code() const;
};

struct SimulationOptions {
  GuardLimits guard;               // bounds of the failure guard
  std::uint64_t guard_every = 0;   // steps between guard checks (steps); 0 = kGuardInterval, at least kGuardMinSteps
  bool stop_on_signal = false;     // a signal (SignalScope) ends run_until as Interrupted
  bool progress = false;           // a progress line on stderr
  double progress_total = 0;       // simulated time the progress line counts to (s)
  double chunk_seconds = 0.2;      // wall time aimed at per chunk (s)
};

constexpr double kGuardInterval = 0.01;        // simulated time between guard checks (s)
constexpr std::uint64_t kGuardMinSteps = 100;  // but at most one check per this many steps (steps)

class Simulation {
 public:
  explicit Simulation(std::unique_ptr<Backend> backend, SimulationOptions options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  Backend& backend() { return *backend_; }
  const Backend& backend() const { return *backend_; }
  const Model& model() const { return backend_->model(); }
  std::uint64_t step() const { return backend_->step_count(); }
  double time() const { return backend_->time(); }
  // steps_of(seconds, this model's dt).
  std::uint64_t steps(double seconds) const;

  // Observers are not owned and must outlive the runs they watch.
  void attach(Observer& o);
  void detach_all();

  // Reads and checks the state now and lets every observer sample it
  // (Frame::first): the first frame of a fresh run.
  Outcome start();
  // Advances to step `target` (nothing if it is not ahead).
  Outcome run_until(std::uint64_t target);
  // run_until(step() + steps(seconds)).
  Outcome run_for(double seconds);

  // The state read at the last checked stop (or by read_state()).
  const DiscState& state() const { return state_; }
  const DiscState& read_state();
  // Ends the backend's diagnostics interval now (e.g. after equilibration).
  Diagnostics take_diagnostics() { return backend_->take_diagnostics(); }
  // Checks `state()` against the guard now; the Stopped outcome if it fails.
  std::optional<Outcome> check();

  double wall_seconds() const { return wall_; }  // inside run_until so far (s)

 private:
  Outcome stopped_by(const GuardTrip& trip);

  std::unique_ptr<Backend> backend_;
  SimulationOptions opt_;
  std::vector<Observer*> observers_;
  DiscState state_;
  Diagnostics diagnostics_;
  std::unique_ptr<Progress> progress_;
  std::uint64_t guard_every_ = 1, chunk_ = 200, step0_ = 0;
  double wall_ = 0;
};

}  // namespace trayseg
