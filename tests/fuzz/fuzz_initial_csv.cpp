// Initial-state CSV (x,y,z,r[,vx,vy,vz]) -> parse_initial_csv ([initial] format = "csv").
// Properties: a refusal names the input; a state that parses has one radius per position,
// every radius finite and > 0, every position and velocity finite, velocities for all or none.
#include <cmath>
#include <cstdint>

#include "fuzz_dem_util.hpp"
#include "mgcd/io/initial_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mgcd::dem::InitialState s;
  try {
    s = mgcd::io::parse_initial_csv(mgcd::fuzz::as_text(data, size), mgcd::fuzz::kSource);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    return 0;
  }
  const std::size_t n = s.position.size();
  MGCD_FUZZ_CHECK(n > 0 && s.radius.size() == n, "sizes");
  MGCD_FUZZ_CHECK(s.velocity.empty() || s.velocity.size() == n, "velocity size");
  for (std::size_t i = 0; i < n; ++i) {
    MGCD_FUZZ_CHECK(mgcd::fuzz::finite3(s.position[i]), "position " + std::to_string(i));
    MGCD_FUZZ_CHECK(std::isfinite(s.radius[i]) && s.radius[i] > 0.0, "radius " + std::to_string(i));
    if (!s.velocity.empty())
      MGCD_FUZZ_CHECK(mgcd::fuzz::finite3(s.velocity[i]), "velocity " + std::to_string(i));
  }
  return 0;
}
