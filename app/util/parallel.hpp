// parallel_for: independent jobs (runs of a report, gaps of a sweep) on a
// few worker threads. Each job writes only its own result slot, so the
// results do not depend on the number of workers or on which runs first.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace trayseg {

// Calls job(i) once for every i in [0, count), `workers` at a time (at
// least 1), taken in increasing order. After each job, finished(i, n) is
// called under a lock with n the number finished so far (for progress
// lines). The first exception a job throws is rethrown once every worker has
// stopped; the other jobs still run.
inline void parallel_for(std::size_t count, int workers, const std::function<void(std::size_t)>& job,
                         const std::function<void(std::size_t, std::size_t)>& finished = {}) {
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex lock;
  std::exception_ptr failure;
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> l(lock);
        if (!failure) failure = std::current_exception();
      }
      std::lock_guard<std::mutex> l(lock);
      ++done;
      if (finished) finished(i, done);
    }
  };
  const std::size_t n = std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(std::max(1, workers)), count));
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < n; ++w) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace trayseg
