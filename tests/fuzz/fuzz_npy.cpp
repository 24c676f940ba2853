// .npy bytes -> parse_boxes_npy and parse_pairs_npy (what mgcd-detect reads for FILE.npy), and
// parse_npy_header. Properties: a refusal names the input; an array that loads has exactly the
// shape its header declares -- (N, 6) float64 boxes bitwise equal to the data bytes, (P, 2)
// pairs with i < j sorted -- and anything else is refused; nothing is allocated for a declared
// shape before it is checked against the bytes present (-malloc_limit_mb catches it otherwise).
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "fuzz_util.hpp"
#include "mgcd/io/npy.hpp"

namespace {
using mgcd::fuzz::kSource;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = mgcd::fuzz::as_text(data, size);
  std::optional<mgcd::io::NpyHeader> header;
  try {
    header = mgcd::io::parse_npy_header(bytes, kSource);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
  }
  auto declared = [&](const char* descr, std::uint64_t columns) {
    return header && header->descr == descr && !header->fortran_order &&
           header->shape.size() == 2 && header->shape[1] == columns &&
           header->shape[0] <= size / (columns * 8) &&
           header->data_offset + header->shape[0] * columns * 8 == size;
  };
  try {
    const std::vector<mgcd::Aabb> boxes = mgcd::io::parse_boxes_npy(bytes, kSource);
    MGCD_FUZZ_CHECK(declared("<f8", 6), "boxes loaded from a header that does not declare them");
    MGCD_FUZZ_CHECK(boxes.size() == header->shape[0], "box count is not the declared shape");
    MGCD_FUZZ_CHECK(boxes.empty() || std::memcmp(boxes.data(), bytes.data() + header->data_offset,
                                                 boxes.size() * sizeof(mgcd::Aabb)) == 0,
                    "boxes differ from the data bytes");
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    MGCD_FUZZ_CHECK(!declared("<f8", 6),
                    "a well-formed box array was refused: " + std::string(e.what()));
  }
  try {
    const mgcd::PairList pairs = mgcd::io::parse_pairs_npy(bytes, kSource);
    MGCD_FUZZ_CHECK(declared("<i8", 2), "pairs loaded from a header that does not declare them");
    MGCD_FUZZ_CHECK(pairs.size() == header->shape[0], "pair count is not the declared shape");
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      std::int64_t ij[2];
      std::memcpy(ij, bytes.data() + header->data_offset + 16 * k, 16);
      MGCD_FUZZ_CHECK(pairs[k].i == ij[0] && pairs[k].j == ij[1] && pairs[k].i < pairs[k].j,
                      "pair " + std::to_string(k) + " differs from its row");
      if (k > 0)
        MGCD_FUZZ_CHECK(mgcd::pair_key(pairs[k - 1]) < mgcd::pair_key(pairs[k]), "pair order");
    }
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
  }
  return 0;
}
