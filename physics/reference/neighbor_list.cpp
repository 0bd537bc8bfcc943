#include "physics/reference/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace trayseg {

void NeighborList::build(const double* x, const double* y, const double* radius, std::size_t n,
                         double Lx, double Ly, double skin) {
  ++builds_;
  double rmax = 0;
  for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, radius[i]);
  // Cells at least one interaction range wide, and not more cells than
  // about one per disc (a sparse gas of tiny discs would otherwise need
  // millions of empty cells).
  const double cell = std::max(2.0 * rmax + skin, std::sqrt(Lx * Ly / double(std::max<std::size_t>(n, 1))));
  // With fewer than 3 cells along x the stencil would see a cell twice:
  // then use a single column.
  int ncx = std::max(1, int(std::floor(Lx / cell)));
  if (ncx < 3) ncx = 1;
  const int ncy = std::max(1, int(std::floor(Ly / cell)));
  const double sx = ncx / Lx, sy = ncy / Ly;
  const std::size_t ncell = std::size_t(ncx) * ncy;

  // Counting sort of discs into cells, in index order within a cell.
  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    // Clamped in double before the conversion (NaN goes to cell 0), so that
    // a blown-up state cannot make the conversion undefined.
    auto clamp_cell = [](double v, int n) { return v >= 0 ? (v < double(n - 1) ? int(v) : n - 1) : 0; };
    const int cx = clamp_cell(x[i] * sx, ncx);
    const int cy = clamp_cell(y[i] * sy, ncy);
    cell_of_[i] = std::uint32_t(cy * ncx + cx);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = std::uint32_t(i);
  }

  offsets_.assign(n + 1, 0);
  // Branch-free appends: every candidate is written, and the end moves on
  // only for those in range (about half of them are, so a branch on the
  // distance would be mispredicted often). A disc has at most 9 cells of
  // candidates, so the buffer always keeps that much room past the end.
  std::uint32_t most = 0;  // discs in the fullest cell
  for (std::size_t c = 0; c < ncell; ++c) most = std::max(most, cell_start_[c + 1] - cell_start_[c]);
  const std::size_t room = 9 * std::size_t(most);
  std::size_t count = 0;
  if (neighbors_.size() < n * 8 + room) neighbors_.resize(n * 8 + room);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = int(cell_of_[i] % ncx), cy = int(cell_of_[i] / ncx);
    int xs[3], nxs = 0;
    if (ncx == 1) {
      xs[nxs++] = 0;
    } else {
      for (int d = -1; d <= 1; ++d) xs[nxs++] = (cx + d + ncx) % ncx;
    }
    if (neighbors_.size() < count + room) neighbors_.resize(2 * (count + room));
    std::uint32_t* out = neighbors_.data();
    const double xi = x[i], yi = y[i], ri = radius[i];
    for (int dy = -1; dy <= 1; ++dy) {
      const int yy = cy + dy;
      if (yy < 0 || yy >= ncy) continue;
      for (int k = 0; k < nxs; ++k) {
        const std::size_t c = std::size_t(yy) * ncx + xs[k];
        for (std::uint32_t p = cell_start_[c]; p < cell_start_[c + 1]; ++p) {
          const std::uint32_t j = cell_items_[p];
          const double dx = minimum_image_wrapped(xi - x[j], Lx);
          const double dyv = yi - y[j];
          const double rc = ri + radius[j] + skin;
          out[count] = j;
          count += std::size_t((dx * dx + dyv * dyv < rc * rc) & (j != i));
        }
      }
    }
    offsets_[i + 1] = std::uint32_t(count);
  }
  neighbors_.resize(count);
}

void NeighborList::index_owners() {
  const std::size_t n = offsets_.empty() ? 0 : offsets_.size() - 1;
  owners_.resize(neighbors_.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) owners_[e] = std::uint32_t(i);
}

void NeighborList::sort_lists(const std::uint32_t* key) {
  const std::size_t n = offsets_.empty() ? 0 : offsets_.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t* b = neighbors_.data() + offsets_[i];
    std::uint32_t* e = neighbors_.data() + offsets_[i + 1];
    // Insertion sort: lists hold about ten entries.
    for (std::uint32_t* p = b + 1; p < e; ++p) {
      const std::uint32_t v = *p;
      std::uint32_t* q = p;
      while (q > b && key[*(q - 1)] > key[v]) { *q = *(q - 1); --q; }
      *q = v;
    }
  }
}

}  // namespace trayseg
