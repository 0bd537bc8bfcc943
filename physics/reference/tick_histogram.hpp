// A histogram of per-step durations (time-stamp counter ticks) in quarter-
// octave bins: four bins per power of two, so a quantile read from it (the
// centre of its bin) is within 12.5% of the true one. Adding is a few
// instructions and touches one counter: cheap enough for every step.
#pragma once

#include <array>
#include <cstdint>

namespace trayseg {

class TickHistogram {
 public:
  void add(std::uint64_t ticks) {
    ++count_[bin(ticks)];
    ++total_;
  }
  void merge(const TickHistogram& o) {
    for (std::size_t k = 0; k < kBins; ++k) count_[k] += o.count_[k];
    total_ += o.total_;
  }
  std::uint64_t total() const { return total_; }

  // The q-quantile (0 < q < 1) in ticks: the centre of the bin that holds it;
  // 0 when nothing was added.
  double quantile(double q) const {
    if (total_ == 0) return 0;
    const double want = q * double(total_);
    std::uint64_t seen = 0;
    for (std::size_t k = 0; k < kBins; ++k) {
      seen += count_[k];
      if (double(seen) >= want && count_[k] > 0) return 0.5 * (lower(k) + lower(k + 1));
    }
    return lower(kBins);
  }

 private:
  static constexpr std::size_t kBins = 4 * 64;
  // Values below 4 have bins of their own (0, 1, 2, 3); from 4 on, bin
  // 4 (b - 1) + m holds [(4 + m) 2^(b-2), (5 + m) 2^(b-2)), b = floor(log2 v).
  static std::size_t bin(std::uint64_t v) {
    if (v < 4) return std::size_t(v);
    const int b = 63 - __builtin_clzll(v);  // v >= 4: not zero
    return std::size_t(4 * (b - 1)) + std::size_t((v >> (b - 2)) & 3);
  }
  static double lower(std::size_t k) {  // the smallest value of bin k (kBins: past the last)
    if (k < 4) return double(k);
    const std::size_t b = k / 4 + 1, m = k % 4;
    return double(4 + m) * double(std::uint64_t(1) << (b - 2));
  }
  std::array<std::uint64_t, kBins> count_{};
  std::uint64_t total_ = 0;
};

}  // namespace trayseg
