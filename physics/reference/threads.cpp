#include "physics/reference/threads.hpp"

#if TRAYSEG_HAVE_FUTEX
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <climits>
#endif
#if TRAYSEG_HAVE_FUTEX && defined(SYS_membarrier)
#include <linux/membarrier.h>
#define TRAYSEG_HAVE_MEMBARRIER 1
#else
#define TRAYSEG_HAVE_MEMBARRIER 0
#endif

namespace trayseg {

bool SpinBarrier::asymmetric_fences() {
#if TRAYSEG_HAVE_MEMBARRIER
  static const bool ok = [] {
    const long cmds = syscall(SYS_membarrier, MEMBARRIER_CMD_QUERY, 0, 0);
    return cmds >= 0 && (cmds & MEMBARRIER_CMD_PRIVATE_EXPEDITED) &&
           syscall(SYS_membarrier, MEMBARRIER_CMD_REGISTER_PRIVATE_EXPEDITED, 0, 0) == 0;
  }();
  return ok;
#else
  return false;
#endif
}

void SpinBarrier::heavy_fence() {
#if TRAYSEG_HAVE_MEMBARRIER
  syscall(SYS_membarrier, MEMBARRIER_CMD_PRIVATE_EXPEDITED, 0, 0);
#endif
}

#if TRAYSEG_HAVE_FUTEX

void SpinBarrier::wake(std::atomic<std::uint32_t>& word) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

std::uint32_t SpinBarrier::sleep(std::atomic<std::uint32_t>& word, std::uint32_t e) {
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  if (light_) heavy_fence();  // the full fence the light arrivals leave out (threads.hpp)
  std::uint32_t w;
  // The kernel sleeps only while the word still holds w: an arrival after
  // the load below makes the wait return at once.
  while (!arrived(e, w = word.load(std::memory_order_seq_cst)))
    syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, w, nullptr, nullptr, 0);
  sleepers_.fetch_sub(1, std::memory_order_relaxed);
  return w;
}

#else

// The arriver stores its word, then reads sleepers_; a sleeper adds itself
// to sleepers_, then reads the word under the mutex (both seq_cst): either
// the sleeper sees the arrival, or the arriver sees the sleeper and takes
// the mutex, which the sleeper holds until it waits on the condition.
void SpinBarrier::wake(std::atomic<std::uint32_t>&) {
  std::lock_guard<std::mutex> lock(mutex_);
  woken_.notify_all();
}

std::uint32_t SpinBarrier::sleep(std::atomic<std::uint32_t>& word, std::uint32_t e) {
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  std::uint32_t w;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!arrived(e, w = word.load(std::memory_order_seq_cst))) woken_.wait(lock);
  }
  sleepers_.fetch_sub(1, std::memory_order_relaxed);
  return w;
}

#endif

WorkerPool::WorkerPool(int n) : gate_(n) {
  for (int t = 1; t < n; ++t)
    threads_.emplace_back([this, t] {
      for (;;) {
        gate_.wait(t);
        if (stop_) return;
        call(*job_, t);
        gate_.wait(t);
      }
    });
}

WorkerPool::~WorkerPool() {
  stop_ = true;
  gate_.wait(0);
  for (auto& th : threads_) th.join();
}

void WorkerPool::run(const std::function<void(int)>& job) {
  job_ = &job;
  gate_.wait(0);  // the workers read job_ after this
  call(job, 0);
  gate_.wait(0);
  job_ = nullptr;
}

}  // namespace trayseg
