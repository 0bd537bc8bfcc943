// Probe (2026-12-22): does prefetchw take a line from another core that has read it?
// g++ -O2 -pthread prefetchw-test.cpp -o pw && for m in 0 1 2 3; do ./pw $m; done
// mode 0: plain stores; 1: prefetchw 10 us before; 2: prefetcht0 before; 3: a same-value store before.
#include <atomic>
#include <cstdio>
#include <cstdint>
#include <thread>
#include <pthread.h>
#include <x86intrin.h>
alignas(64) static double buf[32 * 8];
alignas(64) static std::atomic<int> phase{0};
static void pin(int c) { cpu_set_t s; CPU_ZERO(&s); CPU_SET(c, &s); pthread_setaffinity_np(pthread_self(), sizeof s, &s); }
int main(int argc, char** argv) {
  const int mode = argc > 1 ? atoi(argv[1]) : 0;  // 0 plain, 1 prefetchw early, 2 prefetcht0 early, 3 pre-store early
  std::thread b([] {
    pin(1);
    for (int it = 0; it < 2000; ++it) {
      while (phase.load() != 2 * it + 1) {}
      double s = 0;
      for (int l = 0; l < 32; ++l) s += *(volatile double*)&buf[l * 8];
      if (s == 12345.678) std::puts("x");
      phase.store(2 * it + 2);
    }
  });
  pin(0);
  uint64_t total = 0;
  for (int it = 0; it < 2000; ++it) {
    phase.store(2 * it + 1);
    while (phase.load() != 2 * it + 2) {}
    if (mode == 1) for (int l = 0; l < 32; ++l) asm volatile("prefetchw %0" ::"m"(buf[l * 8]));
    if (mode == 2) for (int l = 0; l < 32; ++l) __builtin_prefetch(&buf[l * 8]);
    if (mode == 3) for (int l = 0; l < 32; ++l) *(volatile double*)&buf[l * 8] = buf[l * 8];
    uint64_t w0 = __rdtsc(); while (__rdtsc() - w0 < 20000) _mm_pause();  // 10 us
    _mm_mfence();
    uint64_t t0 = __rdtsc();
    for (int l = 0; l < 32; ++l) buf[l * 8] += 1.0;
    _mm_mfence();
    total += __rdtsc() - t0;
  }
  b.join();
  std::printf("mode %d: %.0f ticks for 32 stores + mfence\n", mode, double(total) / 2000);
}
