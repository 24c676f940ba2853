#pragma once
/// A plain 3-vector of doubles for the hot kernels. Eigen vectorizes a fixed-size 3-vector as
/// one 2-wide packet plus a scalar, with shuffles between them; the contact kernel written on
/// Eigen::Vector3d ran about twice the instructions of the same arithmetic on scalars. The
/// arrays stay Eigen (same 24-byte layout); kernels load into V3, compute, store back.
/// Every operation is written out in a fixed order (dot: x, then y, then z), so results do not
/// depend on the compiler's vectorization choices.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace mgcd::dem::detail {

struct V3 {
  double x, y, z;
};

[[gnu::always_inline]] inline V3 load(const Eigen::Vector3d& v) noexcept {
  return {v.x(), v.y(), v.z()};
}
[[gnu::always_inline]] inline void store(Eigen::Vector3d& v, const V3& a) noexcept {
  v.x() = a.x;
  v.y() = a.y;
  v.z() = a.z;
}
/// Element i of a packed (n, 3) array of doubles (a std::vector<Eigen::Vector3d>'s data): hot
/// loops take raw __restrict pointers once, so the compiler need not reload every vector's
/// data pointer after each store.
[[gnu::always_inline]] inline V3 load(const double* a, std::size_t i) noexcept {
  return {a[3 * i], a[3 * i + 1], a[3 * i + 2]};
}
[[gnu::always_inline]] inline void store(double* a, std::size_t i, const V3& v) noexcept {
  a[3 * i] = v.x;
  a[3 * i + 1] = v.y;
  a[3 * i + 2] = v.z;
}
/// The packed doubles of a Vector3d array.
[[gnu::always_inline]] inline double* raw(std::vector<Eigen::Vector3d>& v) noexcept {
  return v.empty() ? nullptr : v.data()->data();
}
[[gnu::always_inline]] inline const double* raw(const std::vector<Eigen::Vector3d>& v) noexcept {
  return v.empty() ? nullptr : v.data()->data();
}
[[gnu::always_inline]] inline Eigen::Vector3d to_eigen(const V3& a) noexcept {
  return Eigen::Vector3d(a.x, a.y, a.z);
}
[[gnu::always_inline]] inline V3 operator+(const V3& a, const V3& b) noexcept {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[gnu::always_inline]] inline V3 operator-(const V3& a, const V3& b) noexcept {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
[[gnu::always_inline]] inline V3 operator*(double s, const V3& a) noexcept {
  return {s * a.x, s * a.y, s * a.z};
}
[[gnu::always_inline]] inline V3& operator+=(V3& a, const V3& b) noexcept {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
[[gnu::always_inline]] inline V3& operator-=(V3& a, const V3& b) noexcept {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
[[gnu::always_inline]] inline double dot(const V3& a, const V3& b) noexcept {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[gnu::always_inline]] inline V3 cross(const V3& a, const V3& b) noexcept {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

}  // namespace mgcd::dem::detail
