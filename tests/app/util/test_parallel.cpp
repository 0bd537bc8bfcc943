// The job pool (app/util/parallel.hpp).
#include "app/util/parallel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace trayseg::test {
namespace {

// The job pool of the reports: every job runs once whatever the number of
// workers, `finished` counts 1..count, and a job's exception reaches the
// caller after the other jobs have run.
TEST(ParallelFor, RunsEveryJobOnceAndRethrowsAfterTheRest) {
  for (int workers : {1, 2, 5}) {
    std::vector<int> runs(40, 0);
    std::vector<std::size_t> counts;
    parallel_for(runs.size(), workers, [&](std::size_t i) { ++runs[i]; },
                 [&](std::size_t, std::size_t n) { counts.push_back(n); });
    EXPECT_EQ(std::count(runs.begin(), runs.end(), 1), 40) << workers;
    ASSERT_EQ(counts.size(), 40u);
    for (std::size_t k = 0; k < counts.size(); ++k) EXPECT_EQ(counts[k], k + 1);
    std::vector<int> after(10, 0);
    EXPECT_THROW(parallel_for(after.size(), workers,
                              [&](std::size_t i) {
                                ++after[i];
                                if (i == 3) throw std::runtime_error("job 3");
                              }),
                 std::runtime_error);
    EXPECT_EQ(std::count(after.begin(), after.end(), 1), 10) << workers;
  }
}

}  // namespace
}  // namespace trayseg::test
