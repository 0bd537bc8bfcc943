// Full Verlet neighbour list built from a cell list, for discs on a strip
// periodic in x and bounded by walls in y. "Full": every pair (i, j) is
// stored in the list of i and in the list of j, so that the force on each
// disc is a sum in a fixed order over its own list. That makes the result
// independent of how discs are split among threads.
#pragma once

#include "physics/model/geometry.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trayseg {

class NeighborList {
 public:
  // x must lie in [0, Lx); y may stray slightly outside [0, Ly].
  // Stores j in the list of i when |r_i - r_j| < r_i + r_j + skin.
  void build(const double* x, const double* y, const double* radius, std::size_t n, double Lx,
             double Ly, double skin);

  // Order every disc's list by key[j] (ascending), so that a sum over the
  // list has an order that does not depend on how discs are numbered.
  void sort_lists(const std::uint32_t* key);

  const std::uint32_t* begin(std::size_t i) const { return neighbors_.data() + offsets_[i]; }
  const std::uint32_t* end(std::size_t i) const { return neighbors_.data() + offsets_[i + 1]; }
  std::size_t pair_entries() const { return neighbors_.size(); }

  // The lists as one array: entry e of disc i's list is entries()[e] for e
  // in [offset(i), offset(i + 1)). owners()[e] is that i, once
  // index_owners() has run after the build (4 B per entry).
  std::uint32_t offset(std::size_t i) const { return offsets_[i]; }
  const std::uint32_t* entries() const { return neighbors_.data(); }
  void index_owners();
  const std::uint32_t* owners() const { return owners_.data(); }
  std::uint64_t builds() const { return builds_; }

 private:
  std::vector<std::uint32_t> offsets_, neighbors_, owners_;
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
  std::uint64_t builds_ = 0;
};

}  // namespace trayseg
