#include "app/driver/signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstddef>

namespace trayseg {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal != 0) {
    static const char msg[] = "\ntrayseg: second signal: exiting at once, without a checkpoint\n";
    [[maybe_unused]] const ssize_t k = ::write(2, msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  g_stop_signal = sig;
  static const char msg[] =
      "\ntrayseg: signal received: stopping after the current chunk of steps (a second signal exits at once)\n";
  [[maybe_unused]] const ssize_t k = ::write(2, msg, sizeof msg - 1);
}

const char* volatile g_exit_message = "";

extern "C" void on_exit_signal(int sig) {
  static const char head[] = "\ntrayseg: ";
  [[maybe_unused]] ssize_t k = ::write(2, head, sizeof head - 1);
  const char* m = g_exit_message;
  std::size_t n = 0;
  while (m[n] != '\0') ++n;
  k = ::write(2, m, n);
  k = ::write(2, "\n", 1);
  ::_exit(128 + sig);
}

}  // namespace

struct ExitOnSignal::Saved {
  struct sigaction old_int {}, old_term {};
};

ExitOnSignal::ExitOnSignal(const char* message) : saved_(std::make_unique<Saved>()) {
  g_exit_message = message;
  struct sigaction sa {};
  sa.sa_handler = on_exit_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &saved_->old_int);
  sigaction(SIGTERM, &sa, &saved_->old_term);
}

ExitOnSignal::~ExitOnSignal() {
  sigaction(SIGINT, &saved_->old_int, nullptr);
  sigaction(SIGTERM, &saved_->old_term, nullptr);
}

struct SignalScope::Saved {
  struct sigaction old_int {}, old_term {};
};

SignalScope::SignalScope() : saved_(std::make_unique<Saved>()) {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &saved_->old_int);
  sigaction(SIGTERM, &sa, &saved_->old_term);
}

SignalScope::~SignalScope() {
  sigaction(SIGINT, &saved_->old_int, nullptr);
  sigaction(SIGTERM, &saved_->old_term, nullptr);
  g_stop_signal = 0;
}

int stop_signal() { return g_stop_signal; }

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

}  // namespace trayseg
