// `trayseg bench` (app/studies/bench.hpp) on a small tray.
#include "tests/helpers.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <thread>

namespace trayseg::test {
namespace {

// The bench on a small tray: threads give the same bits, and the machine's
// own ceiling (independent single-thread copies, one per core) is measured.
TEST(BenchCommand, ComparesThreadsWithIndependentCopies) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: no ceiling to measure";
  const std::string log = run_capture(std::string(TRAYSEG_BINARY) + " bench " + TRAYSEG_SOURCE_DIR +
                                      "/scenarios/stripes.toml --set tray.Lx=10 --set tray.Ly=10"
                                      " --seconds 0.05 --rounds 1 2>&1; echo rc=$?");
  // Exit 0: every thread count gave bit-identical final states (1 if not).
  EXPECT_NE(log.find("rc=0"), std::string::npos) << log;
  const std::regex ceiling(R"(threads 2: x[0-9.]+ of the fastest single thread .*; 2 independent copies at once do x([0-9.]+))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, ceiling)) << log;
  EXPECT_GT(std::stod(m[1]), 0.5) << log;  // two cores together do more than half of one
  // The same comparisons round by round, with their median.
  const std::regex rounds(R"(threads 2 against 2 copies at once of the same round: ([0-9]+)%  \(median ([0-9]+)%\))");
  ASSERT_TRUE(std::regex_search(log, m, rounds)) << log;
  EXPECT_EQ(m[1], m[2]) << log;  // one round: its ratio is the median
  EXPECT_GT(std::stod(m[1]), 0.0) << log;
  EXPECT_NE(log.find("threads 2 against threads 1 of the same round: x"), std::string::npos) << log;
}

}  // namespace
}  // namespace trayseg::test
