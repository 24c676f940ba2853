#pragma once
/// The particles, as a struct of arrays (STYLE habit 3): one contiguous array per field, indexed
/// by the particle's slot 0..n-1. Slots are what pair lists and the CSR incidence refer to; `id`
/// is the stable name of a particle for output and restart.
///
/// Masses and inertias are those of the TARGET radius throughout, also while the radius grows
/// (a vanishing mass under a fixed stiffness would be unstable: docs/architecture.md "Physics: the
/// growing stage").

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mgcd::dem {

using Vec3d = Eigen::Vector3d;
static_assert(sizeof(Vec3d) == 24, "Vec3d arrays are read as packed (n, 3) float64");

struct ParticleStore {
  // Hot: read and written every step.
  std::vector<Vec3d> position;  ///< Centre (m). x, y are wrapped into the box at each rebuild.
  std::vector<Vec3d> velocity;  ///< (m/s)
  std::vector<Vec3d> omega;     ///< Angular velocity (rad/s).
  std::vector<Vec3d> force;     ///< Total force of the last force evaluation (N), gravity included.
  std::vector<Vec3d> torque;    ///< Total torque of the last force evaluation (N m).
  std::vector<double> radius;   ///< Current radius (m); below target during the growing stage.
  std::vector<double> inv_mass;     ///< 1 / m (1/kg), m of the target radius.
  std::vector<double> inv_inertia;  ///< 1 / I (1/(kg m^2)), I = 2/5 m R_target^2.
  // Warm: needed by forces or measures, constant during a run.
  std::vector<double> target_radius;  ///< (m)
  std::vector<double> mass;           ///< (kg)
  std::vector<double> inertia;        ///< (kg m^2)
  // Cold: bookkeeping.
  std::vector<std::uint64_t> id;       ///< Stable particle id.
  std::vector<std::uint32_t> species;  ///< Label (e.g. 0 big, 1 small); no physics attached.

  [[nodiscard]] std::size_t size() const noexcept { return position.size(); }
  /// Resizes every array to n (new entries zero).
  void resize(std::size_t n);
  /// Bytes held (capacity).
  [[nodiscard]] std::size_t bytes() const noexcept;
  /// Sets mass, inertia and their inverses from target_radius and density (kg/m^3).
  void set_mass_properties(double density);
  /// Moves slot order[k] to slot k for every array (order is a permutation of 0..n-1).
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace mgcd::dem
