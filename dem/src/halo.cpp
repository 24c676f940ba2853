#include "halo.hpp"

#include <algorithm>

namespace mgcd::dem::detail {

void CutHalo::build(const PieceLayout& layout, const PairList& pairs,
                    const std::vector<Vec3d>& history, const std::vector<std::uint8_t>& touched) {
  const std::size_t pieces = layout.pieces();
  const std::size_t cross = layout.cross_pairs();
  // Mark every end of a cross pair; a slot's record is its rank among the marked slots, so
  // each piece's records are a contiguous run in slot order.
  std::vector<std::uint32_t>& at = mark;
  at.assign(layout.n, 0);
  for (std::size_t c = 0; c < cross; ++c) {
    const Pair& pr = pairs[layout.cross[c]];
    at[pr.i] = 1;
    at[pr.j] = 1;
  }
  slot.clear();
  first.assign(pieces + 1, 0);
  for (std::size_t m = 0; m < pieces; ++m) {
    first[m] = static_cast<std::uint32_t>(slot.size());
    for (std::uint32_t s = layout.first[m]; s < layout.first[m + 1]; ++s)
      if (at[s] != 0) {
        at[s] = static_cast<std::uint32_t>(slot.size());
        slot.push_back(s);
      }
  }
  first[pieces] = static_cast<std::uint32_t>(slot.size());
  record.resize(slot.size());
  ghost_i.resize(cross);
  ghost_j.resize(cross);
  for (std::size_t c = 0; c < cross; ++c) {
    const Pair& pr = pairs[layout.cross[c]];
    ghost_i[c] = at[pr.i];
    ghost_j[c] = at[pr.j];
  }
  const std::size_t incoming = layout.incoming.size();
  incoming_history.resize(incoming);
  incoming_touched.resize(incoming);
  for (std::size_t k = 0; k < incoming; ++k) {
    const std::uint32_t q = layout.cross[layout.incoming[k]];
    incoming_history[k] = history[q];
    incoming_touched[k] = touched[q];
  }
  current = false;
}

void CutHalo::write(const ParticleStore& p, std::size_t m) {
  const double* __restrict x = raw(p.position);
  const double* __restrict v = raw(p.velocity);
  const double* __restrict w = raw(p.omega);
  const double* __restrict r = p.radius.data();
  const double* __restrict t = p.target_radius.data();
  GhostRecord* __restrict out = record.data();
  for (std::uint32_t e = first[m]; e < first[m + 1]; ++e) {
    const std::size_t s = slot[e];
    GhostRecord& g = out[e];
    for (int d = 0; d < 3; ++d) {
      g.x[d] = x[3 * s + d];
      g.v[d] = v[3 * s + d];
      g.w[d] = w[3 * s + d];
    }
    g.radius = r[s];
    g.target = t[s];
  }
}

void CutHalo::prefetch(std::size_t m) const noexcept {
  const char* b = reinterpret_cast<const char*>(record.data() + first[m]);
  const char* e = reinterpret_cast<const char*>(record.data() + first[m + 1]);
  for (const char* c = b; c < e; c += 64) __builtin_prefetch(c, /*write=*/1, /*locality=*/3);
}

}  // namespace mgcd::dem::detail
