#include "mgcd/dem/stability.hpp"

#include <limits>
#include <sstream>

namespace mgcd::dem {

double smallest_contact_time(const ParticleStore& p, double k_n) {
  if (p.size() == 0) return 0.0;
  double m1 = std::numeric_limits<double>::infinity(), m2 = m1;
  for (double m : p.mass) {
    if (m < m1) {
      m2 = m1;
      m1 = m;
    } else if (m < m2) {
      m2 = m;
    }
  }
  const double m_eff = p.size() == 1 ? m1 : m1 * m2 / (m1 + m2);
  return contact_time(m_eff, k_n);
}

std::vector<std::string> time_step_warnings(const ParticleStore& p, const DemParams& params) {
  std::vector<std::string> out;
  const double tc = smallest_contact_time(p, params.k_n);
  if (tc > 0.0 && params.dt > tc / 10.0) {
    std::ostringstream s;
    s.precision(4);
    s << "time step dt = " << params.dt << " s exceeds t_c/10 = " << tc / 10.0
      << " s of the lightest pair (t_c = pi sqrt(m_eff/k_n) = " << tc << " s spans only "
      << tc / params.dt << " steps; 20-50 is usual): results may depend on dt";
    out.push_back(s.str());
  }
  return out;
}

}  // namespace mgcd::dem
