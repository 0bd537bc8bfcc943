// The two Simulations of `trayseg compare` on their threads, and the
// timeline of their common stops (compare_parts.hpp).
#include "app/studies/compare_parts.hpp"

#include <algorithm>
#include <stdexcept>

namespace trayseg::compare_detail {

Lane::Lane(std::unique_ptr<Backend> backend, const SimulationOptions& options)
    : sim_(std::move(backend), options), thread_([this] { loop(); }) {}

Lane::~Lane() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Lane::go(std::uint64_t target) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    target_ = target;
    pending_ = true;
  }
  cv_.notify_all();
}

Outcome Lane::wait() {
  std::unique_lock<std::mutex> lk(mu_);
  cv_.wait(lk, [&] { return !pending_; });
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
  return outcome_;
}

void Lane::loop() {
  std::unique_lock<std::mutex> lk(mu_);
  for (;;) {
    cv_.wait(lk, [&] { return pending_ || quit_; });
    if (quit_) return;
    const std::uint64_t target = target_;
    lk.unlock();
    std::exception_ptr err;
    Outcome r;
    try {
      r = sim_.run_until(target);
    } catch (...) {
      err = std::current_exception();
    }
    lk.lock();
    outcome_ = r;
    error_ = err;
    pending_ = false;
    cv_.notify_all();
  }
}

Timeline::Timeline(bool same_step, double dt_ref, double dt_b2d, double duration)
    : same_step_(same_step), dt_ref_(dt_ref), dt_b2d_(dt_b2d) {
  if (same_step && dt_ref != dt_b2d) throw std::logic_error("compare: the same-step timeline needs one step");
  end_ = same_step ? double(steps_of(duration, dt_ref)) * dt_ref : duration;
}

std::size_t Timeline::add(double interval) {
  Stream s;
  if (same_step_) {
    s.every = std::max<std::uint64_t>(1, steps_of(interval, dt_ref_));
    s.unit = dt_ref_;
  } else {
    s.every = 1;
    s.unit = interval;
  }
  streams_.push_back(s);
  return streams_.size() - 1;
}

void Timeline::drop(std::size_t stream) { streams_.at(stream).on = false; }

double Timeline::interval(std::size_t stream) const {
  const Stream& s = streams_.at(stream);
  return double(s.every) * s.unit;
}

Stop Timeline::first() const {
  Stop stop;
  stop.due.assign(streams_.size(), 1);
  return stop;
}

Stop Timeline::next() {
  if (done_) throw std::logic_error("compare: the timeline is over");
  // The earliest next event, or the end.
  double t = end_;
  for (const Stream& s : streams_)
    if (s.on) t = std::min(t, s.time());
  Stop stop;
  stop.t = t;
  stop.ref = steps_of(t, dt_ref_);
  stop.b2d = steps_of(t, dt_b2d_);
  stop.last = stop.ref == steps_of(end_, dt_ref_) && stop.b2d == steps_of(end_, dt_b2d_);
  stop.due.assign(streams_.size(), 0);
  for (std::size_t k = 0; k < streams_.size(); ++k) {
    Stream& s = streams_[k];
    if (!s.on) continue;
    // Every event of the stream on these steps belongs to this stop.
    while (steps_of(s.time(), dt_ref_) == stop.ref && steps_of(s.time(), dt_b2d_) == stop.b2d) {
      stop.due[k] = 1;
      ++s.k;
    }
  }
  if (stop.last) {
    stop.t = end_;
    done_ = true;
  }
  return stop;
}

}  // namespace trayseg::compare_detail
