// Pair CSV -> parse_pairs_csv. Properties: a refusal names the input; pairs that parse keep the
// format's contract: i < j, sorted by (i, j), no repeats, zero shift.
#include <cstdint>

#include "fuzz_util.hpp"
#include "mgcd/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mgcd::PairList pairs;
  try {
    pairs = mgcd::io::parse_pairs_csv(mgcd::fuzz::as_text(data, size), mgcd::fuzz::kSource);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    return 0;
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const mgcd::Pair& p = pairs[k];
    MGCD_FUZZ_CHECK(p.i < p.j && p.shift == (std::array<std::int8_t, 3>{0, 0, 0}),
                    "pair " + std::to_string(k));
    if (k > 0)
      MGCD_FUZZ_CHECK(mgcd::pair_key(pairs[k - 1]) < mgcd::pair_key(p),
                      "pairs out of order at " + std::to_string(k));
  }
  return 0;
}
