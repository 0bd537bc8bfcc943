// CacheAligned (physics/reference/threads.hpp): the reference backend's
// arrays start on a cache line and keep CacheAligned::kGuard bytes clear
// on both sides, so that no two arrays lie closer than 2 kGuard (the end
// of one thread's range in one array must not sit next to another
// thread's start of the next, where the other core's prefetchers reach).
#include "physics/reference/threads.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace trayseg::test {
namespace {

TEST(CacheAligned, ArraysStartOnALineAndKeepTheirGuardClear) {
  using Array = std::vector<double, CacheAligned<double>>;
  constexpr std::uintptr_t guard = CacheAligned<double>::kGuard;  // (bytes)
  ASSERT_GE(guard, 2 * kCacheLine);  // the adjacent line of a 128-B pair at least
  // Small arrays first, made one after another: without the guard the
  // allocator places such blocks tens of bytes apart.
  std::vector<Array> arrays;
  for (std::size_t n : {1, 7, 8, 9, 16, 993, 4096, 100000}) arrays.emplace_back(n, 1.0);  // (elements)
  for (int round = 0; round < 8; ++round) arrays.emplace_back(std::size_t(3 + round), 2.0);
  for (const Array& a : arrays)
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % kCacheLine, 0u) << a.size() << " elements";
  for (std::size_t i = 0; i < arrays.size(); ++i)
    for (std::size_t j = i + 1; j < arrays.size(); ++j) {
      const auto lo = [&](const Array& a) { return reinterpret_cast<std::uintptr_t>(a.data()) - guard; };
      const auto hi = [&](const Array& a) { return reinterpret_cast<std::uintptr_t>(a.data() + a.size()) + guard; };
      EXPECT_TRUE(hi(arrays[i]) <= lo(arrays[j]) || hi(arrays[j]) <= lo(arrays[i]))
          << "arrays " << i << " (" << arrays[i].size() << " elements) and " << j << " ("
          << arrays[j].size() << ") lie within 2 x " << guard << " B of each other";
    }
}

}  // namespace
}  // namespace trayseg::test
