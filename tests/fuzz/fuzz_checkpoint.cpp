// Checkpoint bytes -> parse_checkpoint (what mgcd-pack --resume reads). Each input is read
// twice: as it is (the checksum refuses nearly every mutation) and "resealed" -- the header's
// payload size and the trailing XXH64 recomputed for the bytes as they are -- so that the
// mutations reach the payload's own checks. Properties: a refusal names the input; a
// checkpoint that loads has the sizes it declares and values a run can continue from, and
// resumes (dem::Simulation from its state) to a finite state or is refused (the constructor's
// invalid_argument, or a run that stops with an error).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fuzz_dem_util.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/checkpoint.hpp"

namespace {

void check_one(std::string_view bytes) {
  mgcd::io::Checkpoint c;
  try {
    c = mgcd::io::parse_checkpoint(bytes, mgcd::fuzz::kSource);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    return;
  }
  const mgcd::dem::SimulationState& s = c.state;
  const std::size_t n = s.particles.size();
  MGCD_FUZZ_CHECK(s.particles.position.size() == n && s.particles.radius.size() == n &&
                      s.neighbors.history.size() == s.neighbors.pairs.size() &&
                      s.wall_history.size() == n,
                  "sizes");
  mgcd::dem::DemParams params;
  params.total_steps = std::max(params.total_steps, s.step + 3);
  try {
    mgcd::dem::Simulation sim(params, s);
    mgcd::fuzz::check_steps_stay_finite(sim, 3);
  } catch (const std::invalid_argument&) {
    // Refused by the engine (mgcd-pack: exit 2 with the message).
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = mgcd::fuzz::as_text(data, size);
  check_one(bytes);
  constexpr std::size_t kHeader = 24, kTrailer = 8;
  if (size < kHeader + kTrailer) return 0;
  std::string sealed(bytes);
  const std::uint64_t payload = size - kHeader - kTrailer;
  std::memcpy(sealed.data() + 16, &payload, 8);
  const std::uint64_t sum = mgcd::io::checkpoint_checksum(sealed.data(), size - kTrailer);
  std::memcpy(sealed.data() + size - kTrailer, &sum, 8);
  check_one(sealed);
  return 0;
}
