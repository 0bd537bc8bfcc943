// SpinBarrier (physics/reference/threads.hpp): every thread leaves a barrier
// with every other's writes before it and the OR of the raised flags, also
// when waiters fall asleep (the arrival must wake them, whichever fences it
// uses: membarrier's plain-store arrivals or seq_cst stores).
#include "physics/reference/threads.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace trayseg::test {
namespace {

TEST(SpinBarrier, EveryThreadLeavesWithEveryArrivalAndFlag) {
  // Three threads on the project's two cores: some waits exceed the spin
  // budget and sleep. Every 7th round one thread is 0.3 ms late (about three
  // times the spins' 0.1 ms), so the others sleep on its word for certain.
  constexpr int kThreads = 3;
  constexpr int kRounds = 3000;
  SpinBarrier barrier(kThreads);
  std::printf("measured: arrivals are %s\n",
              barrier.light_arrivals() ? "plain stores (membarrier)" : "seq_cst stores");
  std::vector<int> written(kThreads, -1);  // plain ints: the barrier orders them
  std::vector<int> errors(kThreads, 0), flags_seen(kThreads, 0);
  auto body = [&](int t) {
    for (int r = 0; r < kRounds; ++r) {
      if (r % 7 == 0 && t == r % kThreads) std::this_thread::sleep_for(std::chrono::microseconds(300));
      written[std::size_t(t)] = r;
      const bool raise = r % 5 == 0 && t == (r / 5) % kThreads;
      const bool any = barrier.wait(t, raise);
      for (int u = 0; u < kThreads; ++u)
        if (written[std::size_t(u)] != r) ++errors[std::size_t(t)];
      if (any != (r % 5 == 0)) ++errors[std::size_t(t)];
      flags_seen[std::size_t(t)] += any ? 1 : 0;
      barrier.wait(t);  // nobody writes round r + 1 before everyone has read round r
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < kThreads; ++t) threads.emplace_back(body, t);
  body(0);
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(errors[std::size_t(t)], 0) << "thread " << t;
    EXPECT_EQ(flags_seen[std::size_t(t)], kRounds / 5) << "thread " << t;
  }
}

}  // namespace
}  // namespace trayseg::test
