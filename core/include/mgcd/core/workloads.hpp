#pragma once
/// Seeded, deterministic box sets: the paper's workloads (monosize, bimodal, uniform sizes) and
/// harder ones (truncated power law, clusters). Shared by the tests, the benchmark and the
/// example of the README, so that each measures the same inputs. Same seed, same boxes, on any
/// platform (own generator and transforms, no std:: distributions).

#include <cstdint>
#include <string>
#include <vector>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/geometry.hpp"

namespace mgcd::workloads {

/// SplitMix64-seeded xoshiro256**: small, fast, identical everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next() noexcept;
  /// Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1p-53; }
  double uniform(double a, double b) noexcept { return a + (b - a) * uniform(); }

 private:
  std::uint64_t s_[4];
};

struct Workload {
  std::vector<Aabb> boxes;
  Domain domain;  ///< Cubic, [0, L)^3; periodic axes as asked.
};

/// Cube sides.
std::vector<double> monosize(std::size_t n, double side);
/// N_b cubes of side w_b then N_s of side w_s (the paper's bimodal set, Sec. III).
std::vector<double> bimodal(std::size_t n_big, double w_big, std::size_t n_small, double w_small);
/// Sides uniform in [s_min, s_max] (the paper's Appendix).
std::vector<double> uniform_sizes(std::size_t n, double s_min, double s_max, std::uint64_t seed);
/// Truncated power law n(s) ~ s^-exponent on [s_min, s_max] (exponent != 1).
std::vector<double> power_law(std::size_t n, double s_min, double s_max, double exponent,
                              std::uint64_t seed);

/// Cubes of the given sides, centres uniform in a cube of edge L chosen so that the volume
/// density sum(s^3) / L^3 equals `density` (the paper's rho). Sides are shuffled into random
/// index order so that big and small boxes interleave.
Workload scatter(std::vector<double> sides, double density, std::uint64_t seed,
                 std::array<bool, 3> periodic = {false, false, false});

/// As scatter, but centres drawn around `clusters` random points (Gaussian-like spread of
/// `spread` * L): dense spots in an otherwise empty domain.
Workload clustered(std::vector<double> sides, double density, std::size_t clusters,
                   double spread, std::uint64_t seed);

}  // namespace mgcd::workloads
