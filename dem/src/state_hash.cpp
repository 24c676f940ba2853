#include <vector>

#include "mgcd/dem/simulation.hpp"

namespace mgcd::dem {

namespace {

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) noexcept {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= b[k];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void vec(const std::vector<T>& v) noexcept {
    bytes(v.data(), v.size() * sizeof(T));
  }
};

}  // namespace

std::uint64_t state_hash(const ParticleStore& p) noexcept {
  Fnv f;
  f.vec(p.position);
  f.vec(p.velocity);
  f.vec(p.omega);
  f.vec(p.radius);
  f.vec(p.force);
  f.vec(p.torque);
  return f.h;
}

std::uint64_t state_hash(const SimulationState& s) noexcept {
  Fnv f;
  f.h = state_hash(s.particles);
  f.bytes(&s.step, sizeof(s.step));
  f.vec(s.neighbors.pairs);
  f.vec(s.neighbors.history);
  f.vec(s.neighbors.ref_position);
  f.vec(s.wall_history);
  return f.h;
}

}  // namespace mgcd::dem
