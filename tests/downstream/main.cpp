// Uses the installed mgcd::core the way a user would: boxes in, pairs out.
#include <cstdio>
#include <vector>

#include <mgcd/core/multigrid.hpp>
#include <mgcd/dem/params.hpp>
#include <mgcd/io/error.hpp>
#include <mgcd/io/files.hpp>

int main() {
  std::vector<mgcd::Aabb> boxes = {
      {{0, 0, 0}, {1, 1, 1}}, {{0.5, 0.5, 0.5}, {2, 2, 2}}, {{5, 5, 5}, {6, 6, 6}}};
  mgcd::Multigrid detector;
  mgcd::PairList pairs;
  const mgcd::Status st = detector.detect(boxes, mgcd::Domain::open(), pairs);
  if (!st.ok() || pairs.size() != 1 || pairs[0].i != 0 || pairs[0].j != 1) {
    std::fprintf(stderr, "downstream: unexpected result (%s)\n", st.message.c_str());
    return 1;
  }
  // mgcd::io (and through it dem, VTK, toml++) links from the install tree too.
  try {
    (void)mgcd::io::read_boxes("this-file-does-not-exist.csv");
    std::fprintf(stderr, "downstream: reading a missing file did not fail\n");
    return 1;
  } catch (const mgcd::io::Error&) {
  }
  mgcd::dem::DemParams params;
  (void)params;
  std::printf("downstream: ok, %zu pair\n", pairs.size());
  return 0;
}
