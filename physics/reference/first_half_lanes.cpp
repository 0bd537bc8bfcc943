// first_half_lanes.hpp, compiled once per instruction set by Highway's
// foreach_target (this file includes itself through HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "physics/reference/first_half_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "physics/reference/first_half_lanes.hpp"

#include <algorithm>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace trayseg {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using DU = hn::RebindToUnsigned<D>;  // 64-bit lanes holding 32-bit words
using VD = hn::Vec<D>;
using VU = hn::Vec<DU>;

// The 64-bit product of two 32-bit words held in 64-bit lanes.
HWY_INLINE VU wide_product(VU a, VU b) {
#if HWY_TARGET == HWY_SCALAR  // one lane: a 64-bit product of values below 2^32
  return a * b;
#else
  const hn::Repartition<std::uint32_t, DU> d32;
  return hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, b));
#endif
}

// Words 0 and 1 of Philox4x32-10 (Random123's philox.h: the same rounds,
// multipliers and key schedule) of the counter (c0, c1, c2, c3) per lane.
HWY_INLINE void philox_01(VU c0, VU c1, VU c2, VU c3, std::uint32_t k0, std::uint32_t k1, VU& w0, VU& w1) {
  const DU du;
  const VU m0 = hn::Set(du, 0xD2511F53u), m1 = hn::Set(du, 0xCD9E8D57u), low = hn::Set(du, 0xFFFFFFFFu);
  for (int round = 0; round < 10; ++round) {
    const VU p0 = wide_product(c0, m0), p1 = wide_product(c2, m1);
    const VU hi0 = hn::ShiftRight<32>(p0), lo0 = hn::And(p0, low);
    const VU hi1 = hn::ShiftRight<32>(p1), lo1 = hn::And(p1, low);
    c0 = hn::Xor(hn::Xor(hi1, c1), hn::Set(du, k0));
    c1 = lo1;
    c2 = hn::Xor(hn::Xor(hi0, c3), hn::Set(du, k1));
    c3 = lo0;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  w0 = c0;
  w1 = c1;
}

// sqrt(3) r123::uneg11<double>(w) of a 32-bit word: int32(w) 2^-31 + 2^-32,
// exact, then the one rounded product (uniform on (-sqrt 3, sqrt 3)).
HWY_INLINE VD uniform_variate(VU w) {
  const D d;
  const DU du;
  // int32(w) + 2^31 as the low bits of 2^52: a double, exactly.
  const VU biased = hn::Or(hn::Xor(w, hn::Set(du, 0x80000000u)), hn::Set(du, 0x4330000000000000ull));
  const VD s = hn::Sub(hn::BitCast(d, biased), hn::Set(d, 4503599627370496.0 + 2147483648.0));
  const VD u = hn::Add(hn::Mul(s, hn::Set(d, 1.0 / 2147483648.0)), hn::Set(d, 0.5 / 2147483648.0));
  return hn::Mul(hn::Set(d, 1.7320508075688772), u);
}

// Where one vector of discs reads and writes: the arrays at disc i, or a
// padded copy of the last, partial vector.
struct Lanes {
  const double *x, *y, *vx, *vy, *fx, *fy, *x0, *y0;
  const std::uint8_t *species, *fixed;
  const std::uint32_t* id;
  double *x_out, *y_out, *vx_out, *vy_out;
};

HWY_INLINE VD one_vector(const FirstHalfLanes& a, const Lanes& p, VD dmax) {
  const D d;
  const DU du;
  const hn::Rebind<std::uint32_t, D> d32;
  const hn::Rebind<std::uint8_t, D> d8;
  const auto big = hn::RebindMask(d, hn::PromoteTo(du, hn::PromoteTo(d32, hn::LoadU(d8, p.species))) ==
                                         hn::Set(du, 1));
  const auto held = hn::RebindMask(d, hn::PromoteTo(du, hn::PromoteTo(d32, hn::LoadU(d8, p.fixed))) !=
                                          hn::Zero(du));
  auto pick = [&](const double (&c)[kSpeciesCount]) {
    return hn::IfThenElse(big, hn::Set(d, c[1]), hn::Set(d, c[0]));
  };
  const VD hdt = hn::Set(d, a.hdt), inv_mass = pick(a.inv_mass);
  const VD x_in = hn::LoadU(d, p.x), y_in = hn::LoadU(d, p.y);
  VD vx = hn::LoadU(d, p.vx), vy = hn::LoadU(d, p.vy);
  // B: the kick (and the previous step's last one, added separately).
  const VD ax = hn::Mul(hn::LoadU(d, p.fx), inv_mass), ay = hn::Mul(hn::LoadU(d, p.fy), inv_mass);
  if (a.pending) {
    vx = hn::Add(vx, hn::Mul(hdt, ax));
    vy = hn::Add(vy, hn::Mul(hdt, ay));
  }
  vx = hn::Add(vx, hn::Mul(hdt, ax));
  vy = hn::Add(vy, hn::Mul(hdt, ay));
  // A
  VD x = hn::Add(x_in, hn::Mul(hdt, vx)), y = hn::Add(y_in, hn::Mul(hdt, vy));
  // O: TrayBath::apply
  const VD decay = pick(a.decay);
  vx = hn::Add(pick(a.u_end), hn::Mul(hn::Sub(vx, pick(a.u_begin)), decay));
  vy = hn::Mul(vy, decay);
  if (a.noise) {
    const VU c0 = hn::Set(du, std::uint32_t(a.step)), c1 = hn::Set(du, std::uint32_t(a.step >> 32));
    const VU c2 = hn::PromoteTo(du, hn::LoadU(d32, p.id)), c3 = hn::Zero(du);  // NoiseStream::TrayNoise
    VU w0, w1;
    philox_01(c0, c1, c2, c3, a.key[0], a.key[1], w0, w1);
    const VD sigma = pick(a.sigma_v);
    vx = hn::Add(vx, hn::Mul(sigma, uniform_variate(w0)));
    vy = hn::Add(vy, hn::Mul(sigma, uniform_variate(w1)));
  }
  // A
  x = hn::Add(x, hn::Mul(hdt, vx));
  y = hn::Add(y, hn::Mul(hdt, vy));
  // A held disc stays where it is, at rest, and does not count as moved.
  x = hn::IfThenElse(held, x_in, x);
  y = hn::IfThenElse(held, y_in, y);
  vx = hn::IfThenZeroElse(held, vx);
  vy = hn::IfThenZeroElse(held, vy);
  hn::StoreU(x, d, p.x_out);
  hn::StoreU(y, d, p.y_out);
  hn::StoreU(vx, d, p.vx_out);
  hn::StoreU(vy, d, p.vy_out);
  const VD ddx = hn::Sub(x, hn::LoadU(d, p.x0)), ddy = hn::Sub(y, hn::LoadU(d, p.y0));
  const VD d2 = hn::Add(hn::Mul(ddx, ddx), hn::Mul(ddy, ddy));
  return hn::Max(dmax, hn::IfThenZeroElse(held, d2));
}

double FirstHalf(const FirstHalfLanes& a) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  VD dmax = hn::Zero(d);
  std::size_t i = a.lo;
  for (; i + N <= a.hi; i += N) {
    const Lanes p{a.x + i,       a.y + i,       a.vx + i,     a.vy + i,     a.fx + i,    a.fy + i,
                  a.x0 + i,      a.y0 + i,      a.species + i, a.fixed + i, a.id + i,    a.x_out + i,
                  a.y_out + i,   a.vx_out + i,  a.vy_out + i};
    dmax = one_vector(a, p, dmax);
  }
  if (i < a.hi) {  // the last discs, in a padded vector whose padding lanes are held discs
    const std::size_t n = a.hi - i;
    constexpr std::size_t M = hn::MaxLanes(D());
    HWY_ALIGN double in[8][M] = {}, out[4][M] = {};
    std::uint8_t species[M] = {}, fixed[M];
    std::fill(fixed, fixed + M, std::uint8_t(1));
    std::uint32_t id[M] = {};
    const double* from[8] = {a.x, a.y, a.vx, a.vy, a.fx, a.fy, a.x0, a.y0};
    for (int k = 0; k < 8; ++k) std::copy(from[k] + i, from[k] + a.hi, in[k]);
    std::copy(a.species + i, a.species + a.hi, species);
    std::copy(a.fixed + i, a.fixed + a.hi, fixed);
    std::copy(a.id + i, a.id + a.hi, id);
    const Lanes p{in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], species, fixed, id,
                  out[0], out[1], out[2], out[3]};
    dmax = one_vector(a, p, dmax);
    double* to[4] = {a.x_out, a.y_out, a.vx_out, a.vy_out};
    for (int k = 0; k < 4; ++k) std::copy(out[k], out[k] + n, to[k] + i);
  }
  return hn::GetLane(hn::MaxOfLanes(d, dmax));
}

}  // namespace HWY_NAMESPACE
}  // namespace trayseg
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace trayseg {

HWY_EXPORT(FirstHalf);

double first_half_lanes(const FirstHalfLanes& a) { return HWY_DYNAMIC_DISPATCH(FirstHalf)(a); }

void set_bath_step(FirstHalfLanes& a, const TrayBath& bath, const TrayBath::StepCoefficients& k,
                   std::uint64_t step) {
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    a.decay[sp] = bath.decay(sp);
    a.sigma_v[sp] = bath.sigma_v(sp);
    a.u_begin[sp] = k.u_begin[sp];
    a.u_end[sp] = k.u_end[sp];
  }
  a.noise = bath.noise_on();
  a.key[0] = bath.rng().key().v[0];
  a.key[1] = bath.rng().key().v[1];
  a.step = step;
}

std::string simd_target() {
  // The dispatch table's choice: the best target both compiled and supported.
  for (const std::int64_t t : hwy::SupportedAndGeneratedTargets()) return hwy::TargetName(t);
  return "none";
}

std::string simd_library() {
  return std::to_string(HWY_MAJOR) + "." + std::to_string(HWY_MINOR) + "." + std::to_string(HWY_PATCH) +
         " (libhwy-dev), SIMD target " + simd_target() + " on this machine";
}

}  // namespace trayseg
#endif
