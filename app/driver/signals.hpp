// SIGINT and SIGTERM while a command runs: the first asks every running
// Simulation that honours signals to stop at its next look (its chunks
// take about 0.2 s of wall time); a second exits at once (128 + signal).
#pragma once

#include <memory>

namespace trayseg {

// Installs the handlers for its lifetime and restores the previous ones.
class SignalScope {
 public:
  SignalScope();
  ~SignalScope();
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;
};

// While it lives, SIGINT and SIGTERM write "trayseg: <message>" to stderr
// and exit at once with 128 + the signal: for work done before any output
// exists (packing an initial state), where there is nothing to save.
// `message` must outlive the scope.
class ExitOnSignal {
 public:
  explicit ExitOnSignal(const char* message);
  ~ExitOnSignal();
  ExitOnSignal(const ExitOnSignal&) = delete;
  ExitOnSignal& operator=(const ExitOnSignal&) = delete;

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;
};

// The signal received since the scope was installed, or 0.
int stop_signal();

// "SIGINT", "SIGTERM", or "a signal".
const char* signal_name(int sig);

}  // namespace trayseg
