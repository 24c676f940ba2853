#pragma once
// Two lanes of doubles for the pair kernel (internal): two contacts at once, one per lane. GCC's
// vector extension (also Clang's), so no ISA-specific code outside sqrt: on x86-64 a D2 is one
// SSE2 register (the baseline; no -march needed). Every lane runs exactly the IEEE operations
// of the scalar law in the same order (no FMA: -ffp-contract=off), so the kernel's results are
// bitwise those of the scalar code in contact_model.hpp, and independent of the lane a contact
// lands in.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mgcd::dem::detail {

using D2 = double __attribute__((vector_size(16)));
using M2 = std::int64_t __attribute__((vector_size(16)));  ///< A lane mask: all ones or zero.

[[gnu::always_inline]] inline D2 splat(double a) noexcept { return D2{a, a}; }

/// Lanes t, t + 1 of a contiguous array (no alignment needed).
[[gnu::always_inline]] inline D2 load2(const double* a) noexcept {
  D2 v;
  std::memcpy(&v, a, sizeof v);
  return v;
}

[[gnu::always_inline]] inline D2 sqrt2(D2 a) noexcept {
#if defined(__SSE2__)
  return _mm_sqrt_pd(a);
#else
  return D2{std::sqrt(a[0]), std::sqrt(a[1])};
#endif
}

/// m ? a : b per lane.
[[gnu::always_inline]] inline D2 select(M2 m, D2 a, D2 b) noexcept {
  const M2 ai = std::bit_cast<M2>(a), bi = std::bit_cast<M2>(b);
  return std::bit_cast<D2>((ai & m) | (bi & ~m));
}

/// |a| per lane (clears the sign bit, as std::fabs).
[[gnu::always_inline]] inline D2 abs2(D2 a) noexcept {
  constexpr std::int64_t kMagnitude = 0x7FFFFFFFFFFFFFFF;
  return std::bit_cast<D2>(std::bit_cast<M2>(a) & M2{kMagnitude, kMagnitude});
}

/// Bit 0: lane 0 of the mask is set; bit 1: lane 1.
[[gnu::always_inline]] inline unsigned bits(M2 m) noexcept {
#if defined(__SSE2__)
  return static_cast<unsigned>(_mm_movemask_pd(std::bit_cast<D2>(m)));
#else
  return (m[0] != 0 ? 1u : 0u) | (m[1] != 0 ? 2u : 0u);
#endif
}
[[gnu::always_inline]] inline bool any(M2 m) noexcept { return bits(m) != 0; }

[[gnu::always_inline]] inline void store2(double* a, D2 v) noexcept {
  std::memcpy(a, &v, sizeof v);
}
/// a & m bitwise: a where the mask is set, +0.0 where it is not.
[[gnu::always_inline]] inline D2 keep(D2 a, M2 m) noexcept {
  return std::bit_cast<D2>(std::bit_cast<M2>(a) & m);
}

/// A 3-vector of each lane.
struct W3 {
  D2 x, y, z;
};

/// Particles k0 (lane 0) and k1 (lane 1) of a packed (n, 3) array.
[[gnu::always_inline]] inline W3 gather3(const double* a, std::uint32_t k0,
                                         std::uint32_t k1) noexcept {
  const double* p = a + 3 * std::size_t{k0};
  const double* r = a + 3 * std::size_t{k1};
  return {D2{p[0], r[0]}, D2{p[1], r[1]}, D2{p[2], r[2]}};
}
/// Stores lane 0 at k0 and lane 1 at k1 (k0 == k1 with equal lanes is harmless).
[[gnu::always_inline]] inline void scatter3(double* a, std::uint32_t k0, std::uint32_t k1,
                                            const W3& v) noexcept {
  double* p = a + 3 * std::size_t{k0};
  double* r = a + 3 * std::size_t{k1};
  p[0] = v.x[0];
  p[1] = v.y[0];
  p[2] = v.z[0];
  r[0] = v.x[1];
  r[1] = v.y[1];
  r[2] = v.z[1];
}

[[gnu::always_inline]] inline W3 operator+(const W3& a, const W3& b) noexcept {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[gnu::always_inline]] inline W3 operator-(const W3& a, const W3& b) noexcept {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
[[gnu::always_inline]] inline W3 operator*(D2 s, const W3& a) noexcept {
  return {s * a.x, s * a.y, s * a.z};
}
[[gnu::always_inline]] inline D2 dot(const W3& a, const W3& b) noexcept {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[gnu::always_inline]] inline W3 cross(const W3& a, const W3& b) noexcept {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline W3 select(M2 m, const W3& a, const W3& b) noexcept {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

}  // namespace mgcd::dem::detail
