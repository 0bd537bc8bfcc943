// The reference backend's threading: a split-phase spin barrier, the pool of
// worker threads, cache-line-aligned arrays, a spin-wait pause and a tick
// counter for the step profile.
//
// Platform pieces, each chosen at compile time:
//   pause        x86: _mm_pause; aarch64: "yield"; else nothing
//   sleeping     Linux: a futex on the barrier word; else a mutex and a
//                condition variable
//   fences       Linux with membarrier(2): an arrival is a plain store, the
//                rare sleeper pays for the ordering; else a seq_cst store
//   ticks        x86: the time-stamp counter (__rdtsc); else
//                std::chrono::steady_clock ticks
// Compiling with -DTRAYSEG_PORTABLE_THREADS=1 forces all four fallbacks
// (to build and test them on a machine that has the fast ones), e.g.
//   cmake -S . -B build-portable -G Ninja -DCMAKE_BUILD_TYPE=Release
//         -DTRAYSEG_PORTABLE_THREADS=ON
// The results do not depend on any of them: they only change how threads
// wait and how the profile measures time.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <new>
#include <thread>
#include <vector>

#if !defined(TRAYSEG_PORTABLE_THREADS)
#define TRAYSEG_PORTABLE_THREADS 0
#endif

#if !TRAYSEG_PORTABLE_THREADS && (defined(__x86_64__) || defined(__i386__))
#define TRAYSEG_HAVE_TSC 1
#define TRAYSEG_PAUSE_X86 1
#include <immintrin.h>
#elif !TRAYSEG_PORTABLE_THREADS && defined(__aarch64__)
#define TRAYSEG_HAVE_TSC 0
#define TRAYSEG_PAUSE_AARCH64 1
#else
#define TRAYSEG_HAVE_TSC 0
#endif

#if !TRAYSEG_PORTABLE_THREADS && defined(__linux__)
#define TRAYSEG_HAVE_FUTEX 1
#else
#define TRAYSEG_HAVE_FUTEX 0
#include <condition_variable>
#include <mutex>
#endif

namespace trayseg {

// A hint to the core that this thread is spinning on a memory word.
inline void cpu_pause() {
#if defined(TRAYSEG_PAUSE_X86)
  _mm_pause();
#elif defined(TRAYSEG_PAUSE_AARCH64)
  asm volatile("yield" ::: "memory");
#endif
}

// A tick counter for timing phases: a fixed fraction of a second per tick,
// the same on every core (x86's invariant time-stamp counter, or steady_clock).
// Only differences of two readings mean anything. (ticks)
inline std::uint64_t read_ticks() {
#if TRAYSEG_HAVE_TSC
  return __rdtsc();
#else
  return std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

// A barrier in which each thread announces its arrival in a cache line of
// its own and reads the others' lines: on the critical path one line goes
// from the last arriver's core to each waiter's, and no line is written by
// two cores (a shared counter would cross between the cores two or three
// times per barrier; one line from core to core costs about 500 ns on the
// machines this runs on, `trayseg bench` prints it). Waiters spin for a
// while (a step takes only tens of microseconds, far less than a futex
// wake-up), then sleep (futex, or a condition variable), so that a machine
// with more runnable threads than cores does not lose whole time slices to
// a spinning waiter.
//
// An arrival must not miss a thread that is going to sleep: the arriver
// stores its word, then reads sleepers_; a sleeper increments sleepers_,
// then reads the word (Dekker's pattern: each side needs a full fence
// between its store and its load). A seq_cst store is that fence on the
// arriver's side, and on x86 it waits for the line to come back from the
// core that spins on it: one round trip per arrival. Where Linux's
// membarrier(2) is available (`light_`), the arriver's fence is only a
// compiler barrier and the sleeper makes every running thread of the
// process execute a full fence instead (MEMBARRIER_CMD_PRIVATE_EXPEDITED),
// after incrementing sleepers_ and before reading the word: either the
// arrival's store comes before that fence and the sleeper sees it, or the
// arriver's read of sleepers_ comes after it and sees the sleeper.
//
// Each arrival may raise a flag; every thread leaves with the OR of all of
// them. A thread's word holds its arrival count (epoch), the flag it
// raised and the one of its previous arrival: a faster thread may already
// have arrived at the next barrier when a slower one reads its word.
//
// The barrier can be split: arrive() announces, depart() waits for the
// others, and between the two a thread may do work that needs nothing the
// others write before they arrive (a split-phase barrier). A thread is at
// most one barrier ahead of another: it arrives at the next barrier only
// after departing from this one.
class SpinBarrier {
 public:
  struct Arrival {
    std::uint32_t epoch;
    bool flag;
  };
  explicit SpinBarrier(int n) : slots_(std::size_t(n)), light_(asymmetric_fences()) {}
  SpinBarrier(const SpinBarrier&) = delete;
  SpinBarrier& operator=(const SpinBarrier&) = delete;
  int size() const { return int(slots_.size()); }
  // Whether arrivals are plain stores (membarrier(2) registered), see above.
  bool light_arrivals() const { return light_; }
  bool wait(int t, bool flag = false) { return depart(t, arrive(t, flag)); }

  Arrival arrive(int t, bool flag) {
    std::atomic<std::uint32_t>& mine = slots_[std::size_t(t)].word;
    const std::uint32_t old = mine.load(std::memory_order_relaxed);
    const std::uint32_t e = ((old >> 2) + 1) & kEpochMask;
    // The store must be ordered before the read of sleepers_ (see above).
    const std::uint32_t word = (e << 2) | ((old & 1) << 1) | (flag ? 1 : 0);
    if (light_) {
      mine.store(word, std::memory_order_release);
      std::atomic_signal_fence(std::memory_order_seq_cst);  // the sleeper's membarrier orders the rest
      if (sleepers_.load(std::memory_order_relaxed) > 0) wake(mine);
    } else {
      mine.store(word, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) wake(mine);
    }
    return {e, flag};
  }

  // Returns once every other thread has arrived; true if any flag was raised.
  bool depart(int t, Arrival a) {
    const std::uint32_t e = a.epoch;
    bool any = a.flag;
    for (std::size_t u = 0; u < slots_.size(); ++u) {
      if (u == std::size_t(t)) continue;
      std::atomic<std::uint32_t>& theirs = slots_[u].word;
      std::uint32_t w = theirs.load(std::memory_order_acquire);
      for (int spins = 0; !arrived(e, w) && spins < kSpins; ++spins) {
        cpu_pause();
        w = theirs.load(std::memory_order_acquire);
      }
      if (!arrived(e, w)) w = sleep(theirs, e);
      any = any || ((w >> 2) == e ? (w & 1) : (w >> 1) & 1);
    }
    return any;
  }

 private:
  // Their epoch is e - 1 (not arrived), e, or e + 1 (arrived, and already at the next barrier).
  static bool arrived(std::uint32_t e, std::uint32_t w) { return ((e - (w >> 2)) & kEpochMask) != 1; }
  // Wakes the threads asleep on `word` (threads.cpp); rare, so out of line.
  void wake(std::atomic<std::uint32_t>& word);
  // Sleeps until `word` shows an arrival at epoch e; returns the word.
  std::uint32_t sleep(std::atomic<std::uint32_t>& word, std::uint32_t e);

  static constexpr int kSpins = 4000;  // pauses before sleeping (about 0.1 ms with x86's pause) (1)
  static constexpr std::uint32_t kEpochMask = (1u << 30) - 1;  // epochs count modulo 2^30
  struct alignas(64) Slot {
    std::atomic<std::uint32_t> word{0};  // epoch << 2 | previous flag << 1 | flag; the futex word
  };
  std::vector<Slot> slots_;
  // Registers the process for membarrier's private expedited command once;
  // false where it is not available (or TRAYSEG_PORTABLE_THREADS).
  static bool asymmetric_fences();
  // The sleeper's side of the fence when light_ (threads.cpp).
  static void heavy_fence();
  const bool light_;
  alignas(64) std::atomic<int> sleepers_{0};  // threads asleep on any slot (rarely written)
#if TRAYSEG_HAVE_FUTEX
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t) &&
                    std::atomic<std::uint32_t>::is_always_lock_free,
                "the futex needs a plain 32-bit word");
#else
  std::mutex mutex_;                 // guards the sleepers' check of a word against a wake-up
  std::condition_variable woken_;    // every sleeper, whatever slot it waits on
#endif
};

// The backend's worker threads: made once and asleep on the gate barrier
// between runs. run(job) calls job(t) on threads t = 0 .. n-1, the caller
// being thread 0, and returns when all of them are done. (Plain threads
// rather than OpenMP, so that ThreadSanitizer sees every edge between
// them.) A throw from job ends the program (std::terminate, as from an
// OpenMP region): the other threads would wait at a barrier for it forever.
class WorkerPool {
 public:
  explicit WorkerPool(int n);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  int size() const { return int(threads_.size()) + 1; }
  void run(const std::function<void(int)>& job);

 private:
  static void call(const std::function<void(int)>& job, int t) noexcept { job(t); }
  SpinBarrier gate_;
  const std::function<void(int)>* job_ = nullptr;  // written by thread 0 between gates only
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

// Arrays that two threads write side by side start on a cache line (64 B),
// so that with thread ranges split at multiples of a line no line holds
// elements of two threads (a line both write every step would bounce
// between the cores). Each array also keeps kGuard bytes clear before and
// after it: a core's prefetchers fetch lines next to the ones it touches,
// so the last thread's end of one array must not lie next to thread 0's
// start of the next (docs/speed.md, "Two threads: the range ends").
constexpr std::size_t kCacheLine = 64;  // (bytes)
template <class T> struct CacheAligned {
  using value_type = T;
  static constexpr std::align_val_t kAlign{kCacheLine};
  static constexpr std::size_t kGuard = 4 * kCacheLine;  // clear on each side of an array (bytes)
  CacheAligned() = default;
  template <class U> CacheAligned(const CacheAligned<U>&) {}
  T* allocate(std::size_t n) {
    if (n > (std::size_t(-1) - 2 * kGuard) / sizeof(T)) throw std::bad_array_new_length();
    char* p = static_cast<char*>(::operator new(n * sizeof(T) + 2 * kGuard, kAlign));
    return reinterpret_cast<T*>(p + kGuard);
  }
  void deallocate(T* p, std::size_t) { ::operator delete(reinterpret_cast<char*>(p) - kGuard, kAlign); }
  template <class U> bool operator==(const CacheAligned<U>&) const { return true; }
  template <class U> bool operator!=(const CacheAligned<U>&) const { return false; }
};

}  // namespace trayseg
