// Box CSV -> parse_boxes_csv (what mgcd-detect --boxes FILE.csv reads). Properties: a refusal
// names the input and a line; boxes that parse, written back as the shortest round-trip text,
// parse to bitwise the same boxes (the format's round-trip promise, csv.hpp).
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "mgcd/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<mgcd::Aabb> boxes;
  try {
    boxes = mgcd::io::parse_boxes_csv(mgcd::fuzz::as_text(data, size), mgcd::fuzz::kSource);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    return 0;
  }
  std::string text(mgcd::io::kBoxesCsvHeader);
  text += '\n';
  for (const mgcd::Aabb& b : boxes)
    for (int k = 0; k < 6; ++k) {
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof buf, k < 3 ? b.lo[k] : b.hi[k - 3]);
      text.append(buf, r.ptr);
      text += k < 5 ? ',' : '\n';
    }
  const std::vector<mgcd::Aabb> back = mgcd::io::parse_boxes_csv(text, mgcd::fuzz::kSource);
  MGCD_FUZZ_CHECK(back.size() == boxes.size(), "box count changed on the round trip");
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (int k = 0; k < 3; ++k)
      MGCD_FUZZ_CHECK(mgcd::fuzz::same_double(back[i].lo[k], boxes[i].lo[k]) &&
                          mgcd::fuzz::same_double(back[i].hi[k], boxes[i].hi[k]),
                      "box " + std::to_string(i) + " changed on the round trip");
  return 0;
}
