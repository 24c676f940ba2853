#include "mgcd/dem/particle_store.hpp"

#include "mgcd/core/parallel.hpp"
#include "mgcd/dem/params.hpp"

namespace mgcd::dem {

namespace {

constexpr std::size_t kGrain = 4096;

template <class T>
void gather(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  par::parallel_for(0, order.size(), kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) tmp[k] = v[order[k]];
  });
  v.swap(tmp);
}

}  // namespace

void ParticleStore::resize(std::size_t n) {
  const Vec3d zero = Vec3d::Zero();
  position.resize(n, zero);
  velocity.resize(n, zero);
  omega.resize(n, zero);
  force.resize(n, zero);
  torque.resize(n, zero);
  radius.resize(n, 0.0);
  inv_mass.resize(n, 0.0);
  inv_inertia.resize(n, 0.0);
  target_radius.resize(n, 0.0);
  mass.resize(n, 0.0);
  inertia.resize(n, 0.0);
  id.resize(n, 0);
  species.resize(n, 0);
}

std::size_t ParticleStore::bytes() const noexcept {
  return (position.capacity() + velocity.capacity() + omega.capacity() + force.capacity() +
          torque.capacity()) * sizeof(Vec3d) +
         (radius.capacity() + inv_mass.capacity() + inv_inertia.capacity() +
          target_radius.capacity() + mass.capacity() + inertia.capacity()) * sizeof(double) +
         id.capacity() * sizeof(std::uint64_t) + species.capacity() * sizeof(std::uint32_t);
}

void ParticleStore::set_mass_properties(double density) {
  for (std::size_t i = 0; i < size(); ++i) {
    const double r = target_radius[i];
    mass[i] = sphere_mass(density, r);
    inertia[i] = 0.4 * mass[i] * r * r;
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / inertia[i];
  }
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  std::vector<Vec3d> t3;
  std::vector<double> t1;
  for (auto* v : {&position, &velocity, &omega, &force, &torque}) gather(*v, order, t3);
  for (auto* v : {&radius, &inv_mass, &inv_inertia, &target_radius, &mass, &inertia})
    gather(*v, order, t1);
  std::vector<std::uint64_t> tid;
  gather(id, order, tid);
  std::vector<std::uint32_t> tsp;
  gather(species, order, tsp);
}

}  // namespace mgcd::dem
