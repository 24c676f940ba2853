// LAMMPS data file (atom_style sphere) -> parse_lammps_data ([initial] format = "lammps").
// Properties: a refusal names the input and a line; a file that parses gives as many atoms as
// its header declares, unique ids, types within the declared atom types, finite positions and
// velocities, radii and densities finite and > 0, a box with positive finite sides; and no
// header count makes the reader allocate beyond what the file can hold.
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "fuzz_dem_util.hpp"
#include "mgcd/io/initial_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mgcd::io::LammpsData d;
  try {
    d = mgcd::io::parse_lammps_data(mgcd::fuzz::as_text(data, size), mgcd::fuzz::kSource);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    return 0;
  }
  const mgcd::dem::InitialState& s = d.state;
  const std::size_t n = s.position.size();
  MGCD_FUZZ_CHECK(n > 0 && s.radius.size() == n && s.id.size() == n && s.species.size() == n &&
                      d.density.size() == n,
                  "sizes");
  MGCD_FUZZ_CHECK(s.velocity.empty() || (s.velocity.size() == n && s.omega.size() == n),
                  "velocity sizes");
  for (const double side : {s.box.lx, s.box.ly, s.box.height})
    MGCD_FUZZ_CHECK(std::isfinite(side) && side > 0.0, "box side " + std::to_string(side));
  std::unordered_set<std::uint64_t> ids;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = "atom slot " + std::to_string(i);
    MGCD_FUZZ_CHECK(ids.insert(s.id[i]).second, "repeated id, " + at);
    MGCD_FUZZ_CHECK(d.atom_types == 0 || s.species[i] < d.atom_types, "type, " + at);
    MGCD_FUZZ_CHECK(mgcd::fuzz::finite3(s.position[i]), "position, " + at);
    MGCD_FUZZ_CHECK(std::isfinite(s.radius[i]) && s.radius[i] > 0.0, "radius, " + at);
    MGCD_FUZZ_CHECK(std::isfinite(d.density[i]) && d.density[i] > 0.0, "density, " + at);
    if (!s.velocity.empty())
      MGCD_FUZZ_CHECK(mgcd::fuzz::finite3(s.velocity[i]) && mgcd::fuzz::finite3(s.omega[i]),
                      "velocity, " + at);
  }
  return 0;
}
