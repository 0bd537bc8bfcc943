// The reference backend's state from outside: holding discs, reading the
// state, checkpoints, diagnostics.
#include "physics/blob.hpp"
#include "physics/model/geometry.hpp"
#include "physics/reference/reference_impl.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trayseg {

void ReferenceBackend::set_fixed(std::size_t disc, bool f) {
  const std::size_t i = slot_.at(disc);
  fixed_[i] = f ? 1 : 0;
  if (f) vx_[i] = vy_[i] = 0;
}

void ReferenceBackend::read_state(DiscState& out) const {
  const std::size_t n = x_.size();
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double xi = std::fmod(x_[i], m_.Lx);
    if (xi < 0) xi += m_.Lx;
    if (xi >= m_.Lx) xi -= m_.Lx;
    const std::size_t k = id_[i];  // the caller's numbering
    out.x[k] = xi;
    out.y[k] = y_[i];
    out.vx[k] = vx_[i];
    out.vy[k] = vy_[i];
    out.diameter[k] = 2.0 * radius_[i];
    out.species[k] = species_[i];
    out.fixed[k] = fixed_[i];
  }
}

// Everything the next step reads. The neighbour list is rebuilt from the
// positions of its last build, so it is the same list in the same order.
std::vector<std::uint8_t> ReferenceBackend::save() const {
  BlobWriter w;
  w.put(std::uint64_t(x_.size()));
  w.put(step_); w.put(diag_step_);
  for (const auto* v : {&x_, &y_, &vx_, &vy_, &fx_, &fy_, &x0_, &y0_, &wall_bottom_, &wall_top_,
                        &fixed_ix_, &fixed_iy_, &radius_})
    w.put(*v);
  w.put(fixed_);
  w.put(species_);
  w.put(id_);
  return w.take();
}

// All or nothing: a blob that does not fit leaves the backend as it was.
void ReferenceBackend::restore(const std::vector<std::uint8_t>& blob) {
  BlobReader r(blob);
  std::uint64_t n = 0, step = 0, diag_step = 0;
  r.get(n);
  if (n != x_.size())
    throw std::runtime_error("checkpoint blob: holds " + std::to_string(n) + " discs, this backend has " +
                             std::to_string(x_.size()));
  r.get(step); r.get(diag_step);
  Doubles v[13];
  for (auto& a : v) r.get_sized(a, n);
  std::vector<std::uint8_t> fixed, species;
  std::vector<std::uint32_t> id;
  r.get_sized(fixed, n);
  r.get_sized(species, n);
  r.get_sized(id, n);
  r.expect_end();
  // Values the next step can use: finite, near the tray (x is wrapped only
  // at list rebuilds, so it may lie a little outside [0, Lx)), real discs.
  for (std::size_t i = 0; i < n; ++i) {
    const double x = v[0][i], y = v[1][i], x0 = v[6][i], y0 = v[7][i], r = v[12][i];
    bool ok = x > -m_.Lx && x < 2 * m_.Lx && y > -m_.Ly && y < 2 * m_.Ly && x0 >= 0 && x0 < m_.Lx &&
              y0 > -m_.Ly && y0 < 2 * m_.Ly && r > 0 && r < m_.Ly && species[i] < kSpeciesCount;
    for (int k = 2; k < 12; ++k) ok = ok && std::isfinite(v[k][i]);
    if (!ok) throw std::runtime_error("checkpoint blob: disc slot " + std::to_string(i) +
                                      " has a position, velocity, force or radius no run can reach");
  }
  {  // id must be a permutation of 0 .. n-1
    std::vector<std::uint8_t> seen(n, 0);
    for (std::uint32_t k : id)
      if (k >= n || seen[k]++) throw std::runtime_error("checkpoint blob: bad disc numbering");
  }
  // Of this backend's discs: each keeps its radius and species (a blob of
  // another scenario with as many discs would otherwise run under this
  // one's model), and a disc is held or not.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t now = slot_[id[i]];
    if (v[12][i] != radius_[now] || species[i] != species_[now] || fixed[i] > 1)
      throw std::runtime_error("checkpoint blob: disc " + std::to_string(id[i]) +
                               " has another radius, species or hold flag than this backend's (a blob of another "
                               "scenario?)");
  }
  step_ = step; diag_step_ = diag_step;
  Doubles* dst[] = {&x_, &y_, &vx_, &vy_, &fx_, &fy_, &x0_, &y0_, &wall_bottom_, &wall_top_,
                    &fixed_ix_, &fixed_iy_, &radius_};
  for (int k = 0; k < 13; ++k) dst[k]->swap(v[k]);
  fixed_.swap(fixed);
  species_.swap(species);
  id_.swap(id);
  xn_ = x_; yn_ = y_; vxn_ = vx_; vyn_ = vy_;
  build_list();
}

Diagnostics ReferenceBackend::take_diagnostics() {
  Diagnostics d;
  d.elapsed = double(step_ - diag_step_) * m_.dt;
  double bottom = 0, top = 0;
  for (std::size_t k = 0; k < x_.size(); ++k) {  // in the caller's numbering: sums in a fixed order
    const std::size_t i = slot_[k];
    bottom += wall_bottom_[i];
    top += wall_top_[i];
    wall_bottom_[i] = wall_top_[i] = 0;
    if (fixed_[i]) {
      d.fixed_index.push_back(std::uint32_t(k));
      d.fixed_force_x.push_back(d.elapsed > 0 ? fixed_ix_[i] / d.elapsed : fx_[i]);
      d.fixed_force_y.push_back(d.elapsed > 0 ? fixed_iy_[i] / d.elapsed : fy_[i]);
    }
    fixed_ix_[i] = fixed_iy_[i] = 0;
  }
  if (d.elapsed > 0) {
    d.wall_force_bottom = bottom / d.elapsed;
    d.wall_force_top = top / d.elapsed;
  }
  d.max_overlap = max_overlap();
  diag_step_ = step_;
  return d;
}

double ReferenceBackend::max_overlap() const {
  double worst = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const double ri = radius_[i];
    for (const std::uint32_t* p = nl_.begin(i); p != nl_.end(i); ++p) {
      const std::uint32_t j = *p;
      const double dx = minimum_image_wrapped(x_[i] - x_[j], m_.Lx), dy = y_[i] - y_[j];
      const double d = ri + radius_[j] - std::sqrt(dx * dx + dy * dy);
      if (d > 0) worst = std::max(worst, d / (2.0 * std::min(ri, radius_[j])));
    }
    worst = std::max(worst, (ri - y_[i]) / (2.0 * ri));
    worst = std::max(worst, (y_[i] + ri - m_.Ly) / (2.0 * ri));
  }
  return worst;
}

}  // namespace trayseg
