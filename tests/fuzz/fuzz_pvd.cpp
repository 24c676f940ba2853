// ParaView collection (.pvd) -> parse_pvd (what a resumed mgcd-pack reads back from its run
// folder to continue the series). Properties: a refusal names the input; entries that parse
// have finite times and non-empty file names.
#include <cmath>
#include <cstdint>

#include "fuzz_util.hpp"
#include "mgcd/io/vtk_series.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<mgcd::io::SeriesEntry> entries;
  try {
    entries = mgcd::io::parse_pvd(mgcd::fuzz::as_text(data, size), mgcd::fuzz::kSource);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    return 0;
  }
  for (const mgcd::io::SeriesEntry& e : entries) {
    MGCD_FUZZ_CHECK(!e.file.empty(), "an entry without a file");
    MGCD_FUZZ_CHECK(std::isfinite(e.time), "an entry whose time is " + std::to_string(e.time));
  }
  return 0;
}
