#include "app/driver/simulation.hpp"

#include "app/driver/signals.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <stdexcept>

namespace trayseg {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

std::uint64_t steps_of(double seconds, double dt) {
  const double n = seconds / dt;
  // 9.2e18 steps fit a 64-bit count; no run comes near it (the scenario refuses far fewer).
  if (!(seconds >= 0) || !(dt > 0) || !(n < 9.2e18))
    throw std::invalid_argument("cannot count " + std::to_string(seconds) + " s in steps of " + std::to_string(dt) +
                                " s");
  return std::uint64_t(std::llround(n));
}

Cadence::Cadence(double interval, double dt) {
  (void)steps_of(interval, dt);  // refuses what cannot be counted in steps
  ratio_ = std::max(1.0, interval / dt);  // an interval below one step samples every step
}

Cadence Cadence::every_steps(std::uint64_t steps) {
  Cadence c;
  c.ratio_ = double(steps);
  return c;
}

std::uint64_t Cadence::step_of(std::uint64_t k) const { return std::uint64_t(std::llround(double(k) * ratio_)); }

std::uint64_t Cadence::next_after(std::uint64_t step) const {
  if (ratio_ <= 0) return kNever;
  // A first guess, then the exact answer by comparing grid steps.
  std::uint64_t k = std::uint64_t(std::floor(double(step) / ratio_));
  while (k > 0 && step_of(k) > step) --k;
  while (step_of(k) <= step) ++k;
  return step_of(k);
}

bool Cadence::due(std::uint64_t step) const {
  if (ratio_ <= 0) return false;
  const std::uint64_t k = std::uint64_t(std::llround(double(step) / ratio_));
  for (std::uint64_t j = k > 0 ? k - 1 : 0; j <= k + 1; ++j)
    if (step_of(j) == step) return true;
  return false;
}

int Outcome::exit_code() const {
  switch (status) {
    case Status::Completed: return 0;
    case Status::Interrupted: return 128 + signal;
    case Status::Stopped:
    case Status::Error: break;
  }
  return 1;
}

Simulation::Simulation(std::unique_ptr<Backend> backend, SimulationOptions options)
    : backend_(std::move(backend)), opt_(options) {
  if (!backend_) throw std::invalid_argument("Simulation: no backend");
  guard_every_ = opt_.guard_every > 0 ? opt_.guard_every
                                      : std::max(kGuardMinSteps, steps_of(kGuardInterval, model().dt));
  step0_ = step();
  progress_ = std::make_unique<Progress>(opt_.progress, time());
  backend_->read_state(state_);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

std::uint64_t Simulation::steps(double seconds) const { return steps_of(seconds, model().dt); }

void Simulation::attach(Observer& o) { observers_.push_back(&o); }
void Simulation::detach_all() { observers_.clear(); }

const DiscState& Simulation::read_state() {
  backend_->read_state(state_);
  return state_;
}

Outcome Simulation::stopped_by(const GuardTrip& trip) {
  Outcome o;
  o.status = Outcome::Status::Stopped;
  o.step = step();
  o.time = time();
  o.trip = trip;
  o.message = describe(trip, state_, step(), time(), backend_->name());
  return o;
}

std::optional<Outcome> Simulation::check() {
  const Model& m = model();
  if (auto trip = check_state(state_, m, backend_->name(), opt_.guard)) return stopped_by(*trip);
  if (auto trip = check_overlap(state_, m, backend_->name(), backend_->max_overlap(), opt_.guard))
    return stopped_by(*trip);
  return std::nullopt;
}

Outcome Simulation::start() {
  read_state();
  bool diag = false;
  for (Observer* o : observers_) diag = diag || o->wants_diagnostics();
  if (diag) diagnostics_ = backend_->take_diagnostics();
  if (auto stop = check()) return *stop;
  Frame f{step(), time(), &state_, diag ? &diagnostics_ : nullptr, true, false};
  for (Observer* o : observers_) o->sample(f);
  for (Observer* o : observers_) o->checked(f);
  Outcome done;
  done.step = step();
  done.time = time();
  return done;
}

Outcome Simulation::run_for(double seconds) { return run_until(step() + steps(seconds)); }

Outcome Simulation::run_until(std::uint64_t target) {
  const Clock::time_point t0 = Clock::now();
  const double n = double(state_.size());
  Outcome out;
  std::vector<char> samples(observers_.size());
  try {
    while (step() < target) {
      const std::uint64_t now = step();
      if (opt_.stop_on_signal && stop_signal() != 0) {
        read_state();
        if (auto stop = check()) {
          out = *stop;
        } else {
          out.status = Outcome::Status::Interrupted;
          out.signal = stop_signal();
        }
        break;
      }
      std::uint64_t next = std::min({target, now + chunk_, (now / guard_every_ + 1) * guard_every_});
      for (Observer* o : observers_) next = std::min(next, o->next_sample(now));
      const bool last = next == target;
      bool any = false, diag = false;
      for (std::size_t k = 0; k < observers_.size(); ++k) {
        samples[k] = observers_[k]->next_sample(now) == next || (last && observers_[k]->samples_at_end());
        any = any || samples[k];
        diag = diag || (samples[k] && observers_[k]->wants_diagnostics());
      }
      const Clock::time_point c0 = Clock::now();
      backend_->advance(next - now);
      // Aim at chunk_seconds of wall time per chunk: progress stays live and
      // a signal is answered within that.
      chunk_ = std::max<std::uint64_t>(
          10, std::uint64_t(double(next - now) * opt_.chunk_seconds / std::max(seconds_since(c0), 1e-4)));
      if (any || last || next % guard_every_ == 0) {
        read_state();
        if (diag) diagnostics_ = backend_->take_diagnostics();
        // At a sample with diagnostics the backend has just measured the overlap.
        std::optional<GuardTrip> trip = check_state(state_, model(), backend_->name(), opt_.guard);
        if (!trip)
          trip = check_overlap(state_, model(), backend_->name(),
                               diag ? diagnostics_.max_overlap : backend_->max_overlap(), opt_.guard);
        if (trip) {
          out = stopped_by(*trip);
          break;
        }
        const Frame f{next, time(), &state_, diag ? &diagnostics_ : nullptr, false, last};
        for (std::size_t k = 0; k < observers_.size(); ++k)
          if (samples[k]) observers_[k]->sample(f);
        for (Observer* o : observers_) o->checked(f);
      }
      progress_->update(time(), opt_.progress_total, wall_ + seconds_since(t0), double(step() - step0_) * n);
    }
  } catch (const std::bad_alloc&) {
    out = Outcome{};
    out.status = Outcome::Status::Error;
    out.message = "the run stopped at step " + std::to_string(step()) +
                  ": out of memory (an allocation failed; the scene needs more memory than is free)";
  } catch (const std::exception& e) {
    out = Outcome{};
    out.status = Outcome::Status::Error;
    out.message = "the run stopped on an error at step " + std::to_string(step()) + ": " + e.what();
  }
  wall_ += seconds_since(t0);
  out.step = step();
  out.time = time();
  if (!out.ok() || time() >= opt_.progress_total - 0.5 * model().dt)
    progress_->finish(time(), opt_.progress_total, wall_, double(step() - step0_) * n);
  return out;
}

}  // namespace trayseg
