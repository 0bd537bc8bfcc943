// The same scenario and seed give the same bits on 1 and 2 threads (993
// discs: the two threads own 497 and 496 of them).
#include "helpers.hpp"
#include "initial_state.hpp"
#include "run.hpp"

#include <gtest/gtest.h>

namespace trayseg::test {
namespace {

TEST(Determinism, ThreadCountDoesNotChangeBits) {
  const Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  ASSERT_EQ(init.size(), 306u + 687u);
  std::vector<std::uint64_t> hashes;
  for (int threads : {1, 2}) {
    auto b = make_backend(s, init, threads);
    // 0.05 s: about 8000 steps, with collisions, neighbour-list rebuilds and noise.
    b->advance(3000);
    b->advance(5333);
    DiscState end;
    b->read_state(end);
    hashes.push_back(state_hash(end));
  }
  EXPECT_EQ(hashes[0], hashes[1]);

}

// Splitting a run into chunks does not change it either.
TEST(Determinism, ChunkingDoesNotChangeBits) {
  Scenario s = load_scenario(std::string(TRAYSEG_SOURCE_DIR) + "/scenarios/stripes.toml", {});
  const DiscState init = build_initial_state(s);
  auto a = make_backend(s, init, 2), b = make_backend(s, init, 1);
  a->advance(4000);
  for (int k = 0; k < 40; ++k) b->advance(100);
  DiscState sa, sb;
  a->read_state(sa);
  b->read_state(sb);
  EXPECT_EQ(state_hash(sa), state_hash(sb));
}

}  // namespace
}  // namespace trayseg::test
