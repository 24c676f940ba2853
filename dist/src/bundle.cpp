#include "mgcd/dist/bundle.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <type_traits>

namespace mgcd::dist {

static_assert(sizeof(dem::ParticleStore) == 13 * sizeof(std::vector<double>),
              "a ParticleStore array is missing from for_each_array (bundle.hpp)");

namespace {

struct Reader {
  std::span<const std::byte> bytes;
  std::size_t at = 0;
  template <class T>
  T get() {
    if (at + sizeof(T) > bytes.size())
      throw std::runtime_error("mgcd::dist: a particle record ends early (a truncated message)");
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  dem::Vec3d get3() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
};

bool all_zero_bits(const dem::Vec3d& h) {
  const auto b = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  return (b(h.x()) | b(h.y()) | b(h.z())) == 0;
}

// Gathers from[ks[0]], from[ks[1]], ... onto the end of to.
template <class T>
void gather_into(std::vector<T>& to, const std::vector<T>& from,
                 std::span<const std::uint32_t> ks) {
  const std::size_t at = to.size();
  to.resize(at + ks.size());
  T* out = to.data() + at;
  for (std::size_t q = 0; q < ks.size(); ++q) out[q] = from[ks[q]];
}

template <class T>
std::byte* write(std::byte* at, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::memcpy(at, &v, sizeof(T));
  return at + sizeof(T);
}
std::byte* write(std::byte* at, const dem::Vec3d& v) {
  std::memcpy(at, v.data(), 3 * sizeof(double));
  return at + 3 * sizeof(double);
}

// Bytes of one element of a per-particle array in a record.
template <class T>
constexpr std::size_t record_bytes() {
  if constexpr (std::is_same_v<T, dem::Vec3d>)
    return 3 * sizeof(double);
  else
    return sizeof(T);
}

// A record's bytes: every per-particle array's element, then 4 bytes of history count and 32
// per history.
std::size_t record_fixed() {
  static const std::size_t bytes = [] {
    std::size_t n = 0;
    const Bundle empty;
    for_each_array(
        [&](const auto& v) { n += record_bytes<typename std::decay_t<decltype(v)>::value_type>(); },
        empty);
    return n;
  }();
  return bytes;
}
constexpr std::size_t kHistoryRecord = sizeof(std::uint64_t) + 3 * sizeof(double);

}  // namespace

const dem::Vec3d* Bundle::find_history(std::size_t k, std::uint64_t partner) const {
  const auto b = history_partner.begin() + history_start[k];
  const auto e = history_partner.begin() + history_start[k + 1];
  const auto it = std::lower_bound(b, e, partner);
  if (it == e || *it != partner) return nullptr;
  return &history[static_cast<std::size_t>(it - history_partner.begin())];
}

void append(Bundle& to, const Bundle& from, std::size_t k) {
  for_each_array([k](auto& t, const auto& f) { t.push_back(f[k]); }, to, from);
  for (std::uint32_t h = from.history_start[k]; h < from.history_start[k + 1]; ++h) {
    to.history_partner.push_back(from.history_partner[h]);
    to.history.push_back(from.history[h]);
  }
  to.history_start.push_back(static_cast<std::uint32_t>(to.history.size()));
}

void append(Bundle& to, const Bundle& from, std::span<const std::uint32_t> ks) {
  for_each_array([ks](auto& t, const auto& f) { gather_into(t, f, ks); }, to, from);
  std::size_t histories = 0;
  for (std::uint32_t k : ks) histories += from.history_start[k + 1] - from.history_start[k];
  to.history_partner.reserve(to.history_partner.size() + histories);
  to.history.reserve(to.history.size() + histories);
  to.history_start.reserve(to.history_start.size() + ks.size());
  for (std::uint32_t k : ks) {
    const std::uint32_t h0 = from.history_start[k], h1 = from.history_start[k + 1];
    to.history_partner.insert(to.history_partner.end(), from.history_partner.begin() + h0,
                              from.history_partner.begin() + h1);
    to.history.insert(to.history.end(), from.history.begin() + h0, from.history.begin() + h1);
    to.history_start.push_back(static_cast<std::uint32_t>(to.history.size()));
  }
}

namespace {

// Appends particle k's record with room for `histories` history records after its count;
// returns where they go.
std::byte* append_record(const Bundle& b, std::size_t k, std::uint32_t histories, Bytes& out) {
  const std::size_t start = out.size();
  out.resize(start + record_fixed() + sizeof(std::uint32_t) + histories * kHistoryRecord);
  std::byte* at = out.data() + start;
  for_each_array([&](const auto& v) { at = write(at, v[k]); }, b);
  return write(at, histories);
}

}  // namespace

void pack(const Bundle& b, std::size_t k, Bytes& out) {
  const std::uint32_t h0 = b.history_start[k], h1 = b.history_start[k + 1];
  std::byte* at = append_record(b, k, h1 - h0, out);
  for (std::uint32_t h = h0; h < h1; ++h) {
    at = write(at, b.history_partner[h]);
    at = write(at, b.history[h]);
  }
}

void pack_ghost(const Bundle& b, std::size_t k, Bytes& out) { (void)append_record(b, k, 0, out); }

void unpack(std::span<const std::byte> bytes, Bundle& out) {
  Reader r{bytes};
  while (r.at < bytes.size()) {
    for_each_array(
        [&](auto& v) {
          using T = typename std::decay_t<decltype(v)>::value_type;
          if constexpr (std::is_same_v<T, dem::Vec3d>)
            v.push_back(r.get3());
          else
            v.push_back(r.get<T>());
        },
        out);
    const auto count = r.get<std::uint32_t>();
    for (std::uint32_t h = 0; h < count; ++h) {
      out.history_partner.push_back(r.get<std::uint64_t>());
      out.history.push_back(r.get3());
    }
    out.history_start.push_back(static_cast<std::uint32_t>(out.history.size()));
  }
}

std::vector<std::uint32_t> sort_by_slot(Bundle& b) {
  std::vector<std::uint32_t> order(b.size());
  std::iota(order.begin(), order.end(), 0u);
  // Mostly sorted already (a rank's staying particles, then each sender's, in slot order).
  if (std::is_sorted(b.global_slot.begin(), b.global_slot.end())) return order;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) keyed[k] = {b.global_slot[k], order[k]};
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t k = 0; k < b.size(); ++k) order[k] = keyed[k].second;
  Bundle sorted;
  append(sorted, b, order);
  b = std::move(sorted);
  return order;
}

void file_histories(Bundle& b, const dem::NeighborState& list,
                    std::span<const std::uint8_t> owned) {
  const std::size_t n = b.size();
  const dem::ParticleStore& p = b.particles;
  // A counting sort by owner end (two passes over the pairs), then each end's short run sorted
  // by partner id.
  b.history_start.assign(n + 1, 0);
  const auto filed = [&](std::size_t q) { return !all_zero_bits(list.history[q]); };
  for (std::size_t q = 0; q < list.pairs.size(); ++q) {
    if (!filed(q)) continue;
    const Pair& pr = list.pairs[q];
    if (owned[pr.i]) ++b.history_start[pr.i + 1];
    if (owned[pr.j]) ++b.history_start[pr.j + 1];
  }
  std::partial_sum(b.history_start.begin(), b.history_start.end(), b.history_start.begin());
  b.history_partner.resize(b.history_start.back());
  b.history.resize(b.history_start.back());
  std::vector<std::uint32_t> at(b.history_start.begin(), b.history_start.end() - 1);
  for (std::size_t q = 0; q < list.pairs.size(); ++q) {
    if (!filed(q)) continue;
    const Pair& pr = list.pairs[q];
    const dem::Vec3d& h = list.history[q];
    if (owned[pr.i]) {
      b.history_partner[at[pr.i]] = p.id[pr.j];
      b.history[at[pr.i]++] = h;
    }
    if (owned[pr.j]) {
      b.history_partner[at[pr.j]] = p.id[pr.i];
      b.history[at[pr.j]++] = -h;
    }
  }
  std::vector<std::pair<std::uint64_t, dem::Vec3d>> run;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t h0 = b.history_start[k], h1 = b.history_start[k + 1];
    if (h1 - h0 < 2 ||
        std::is_sorted(b.history_partner.begin() + h0, b.history_partner.begin() + h1))
      continue;
    run.clear();
    for (std::uint32_t h = h0; h < h1; ++h) run.emplace_back(b.history_partner[h], b.history[h]);
    std::sort(run.begin(), run.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::uint32_t h = h0; h < h1; ++h) {
      b.history_partner[h] = run[h - h0].first;
      b.history[h] = run[h - h0].second;
    }
  }
}

void apply_histories(const Bundle& b, dem::NeighborState& list) {
  apply_histories(b, b.particles.id, list);
}

void apply_histories(const Bundle& b, std::span<const std::uint64_t> id,
                     dem::NeighborState& list) {
  list.history.resize(list.pairs.size());
  for (std::size_t q = 0; q < list.pairs.size(); ++q) {
    const Pair& pr = list.pairs[q];
    if (const dem::Vec3d* h = b.find_history(pr.i, id[pr.j])) {
      list.history[q] = *h;
    } else if (const dem::Vec3d* g = b.find_history(pr.j, id[pr.i])) {
      list.history[q] = -*g;
    } else {
      list.history[q] = dem::Vec3d::Zero();
    }
  }
}

}  // namespace mgcd::dist
