// Counter-based random numbers (Random123 Philox4x32-10): every value is a
// pure function of (seed, step, disc, stream), so the noise does not depend on
// thread count, iteration order, backend or restarts.
#pragma once

#include <Random123/boxmuller.hpp>
#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include <cstdint>

namespace trayseg {

enum class NoiseStream : std::uint32_t {
  TrayNoise = 0,     // the white noise force xi_i(t) of eq. (3)
  InitPlacement = 1, // random initial positions and diameters
  InitDiameter = 2,
  Shuffle = 3,       // label shuffles of the analysis
};

enum class NoiseDistribution { Gaussian, Uniform };

struct Pair2 {
  double x, y;
};

// A seed for an independent sub-run `index` of a run seeded `seed`
// (splitmix64 of both): nearby seeds and indices give unrelated Philox keys,
// so sub-run k of seed 1 shares no stream with sub-run k - 1 of seed 2.
constexpr std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
constexpr std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t index) {
  return splitmix64(splitmix64(seed) ^ splitmix64(index + 0x6a09e667f3bcc909ull));
}

class CounterRng {
 public:
  explicit CounterRng(std::uint64_t seed) {
    key_ = {{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  }

  // Four raw 32-bit words for (counter, index, stream).
  r123::Philox4x32::ctr_type raw(std::uint64_t counter, std::uint32_t index, NoiseStream stream) const {
    r123::Philox4x32::ctr_type c = {{static_cast<std::uint32_t>(counter),
                                      static_cast<std::uint32_t>(counter >> 32), index,
                                      static_cast<std::uint32_t>(stream)}};
    return r123::Philox4x32()(c, key_);
  }

  // Two independent variates of zero mean and unit variance.
  Pair2 pair(std::uint64_t counter, std::uint32_t index, NoiseStream stream,
             NoiseDistribution dist) const {
    const auto r = raw(counter, index, stream);
    if (dist == NoiseDistribution::Uniform) {
      // Uniform on (-sqrt 3, sqrt 3): variance 1 (Duenweg & Paul 1991).
      constexpr double s3 = 1.7320508075688772;
      return {s3 * r123::uneg11<double>(r.v[0]), s3 * r123::uneg11<double>(r.v[1])};
    }
    const std::uint64_t a = (std::uint64_t(r.v[0]) << 32) | r.v[1];
    const std::uint64_t b = (std::uint64_t(r.v[2]) << 32) | r.v[3];
    const r123::double2 g = r123::boxmuller(a, b);
    return {g.x, g.y};
  }

  // The Philox key: the seed's low and high words.
  const r123::Philox4x32::key_type& key() const { return key_; }

  // Two uniforms in (0, 1].
  Pair2 uniform01(std::uint64_t counter, std::uint32_t index, NoiseStream stream) const {
    const auto r = raw(counter, index, stream);
    const std::uint64_t a = (std::uint64_t(r.v[0]) << 32) | r.v[1];
    const std::uint64_t b = (std::uint64_t(r.v[2]) << 32) | r.v[3];
    return {r123::u01<double>(a), r123::u01<double>(b)};
  }

 private:
  r123::Philox4x32::key_type key_;
};

}  // namespace trayseg
