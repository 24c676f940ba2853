#include "mgcd/dist/bundle.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <numeric>
#include <stdexcept>

namespace mgcd::dist {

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

void push_particle(dem::ParticleStore& p, const dem::ParticleStore& from, std::size_t k) {
  p.position.push_back(from.position[k]);
  p.velocity.push_back(from.velocity[k]);
  p.omega.push_back(from.omega[k]);
  p.force.push_back(from.force[k]);
  p.torque.push_back(from.torque[k]);
  p.radius.push_back(from.radius[k]);
  p.inv_mass.push_back(from.inv_mass[k]);
  p.inv_inertia.push_back(from.inv_inertia[k]);
  p.target_radius.push_back(from.target_radius[k]);
  p.mass.push_back(from.mass[k]);
  p.inertia.push_back(from.inertia[k]);
  p.id.push_back(from.id[k]);
  p.species.push_back(from.species[k]);
}

}  // namespace

const dem::Vec3d* Bundle::find_history(std::size_t k, std::uint64_t partner) const {
  const auto b = history_partner.begin() + history_start[k];
  const auto e = history_partner.begin() + history_start[k + 1];
  const auto it = std::lower_bound(b, e, partner);
  if (it == e || *it != partner) return nullptr;
  return &history[static_cast<std::size_t>(it - history_partner.begin())];
}

void append(Bundle& to, const Bundle& from, std::size_t k) {
  push_particle(to.particles, from.particles, k);
  to.wall_history.push_back(from.wall_history[k]);
  to.global_slot.push_back(from.global_slot[k]);
  to.ref_position.push_back(from.ref_position[k]);
  to.ref_radius.push_back(from.ref_radius[k]);
  for (std::uint32_t h = from.history_start[k]; h < from.history_start[k + 1]; ++h) {
    to.history_partner.push_back(from.history_partner[h]);
    to.history.push_back(from.history[h]);
  }
  to.history_start.push_back(static_cast<std::uint32_t>(to.history.size()));
}

namespace {

// Gathers from[ks[0]], from[ks[1]], ... onto the end of to.
template <class T>
void gather_into(std::vector<T>& to, const std::vector<T>& from,
                 std::span<const std::uint32_t> ks) {
  const std::size_t at = to.size();
  to.resize(at + ks.size());
  T* out = to.data() + at;
  for (std::size_t q = 0; q < ks.size(); ++q) out[q] = from[ks[q]];
}

}  // namespace

void append(Bundle& to, const Bundle& from, std::span<const std::uint32_t> ks) {
  dem::ParticleStore& p = to.particles;
  const dem::ParticleStore& f = from.particles;
  for (auto m :
       {&dem::ParticleStore::position, &dem::ParticleStore::velocity, &dem::ParticleStore::omega,
        &dem::ParticleStore::force, &dem::ParticleStore::torque})
    gather_into(p.*m, f.*m, ks);
  for (auto m : {&dem::ParticleStore::radius, &dem::ParticleStore::inv_mass,
                 &dem::ParticleStore::inv_inertia, &dem::ParticleStore::target_radius,
                 &dem::ParticleStore::mass, &dem::ParticleStore::inertia})
    gather_into(p.*m, f.*m, ks);
  gather_into(p.id, f.id, ks);
  gather_into(p.species, f.species, ks);
  gather_into(to.wall_history, from.wall_history, ks);
  gather_into(to.global_slot, from.global_slot, ks);
  gather_into(to.ref_position, from.ref_position, ks);
  gather_into(to.ref_radius, from.ref_radius, ks);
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

// A record's bytes: the fixed part, then 4 bytes of history count and 32 per history.
constexpr std::size_t kRecordFixed =
    2 * sizeof(std::uint64_t) + sizeof(std::uint32_t) + 7 * 3 * sizeof(double) + 7 * sizeof(double);
constexpr std::size_t kHistoryRecord = sizeof(std::uint64_t) + 3 * sizeof(double);

template <class T>
std::byte* write(std::byte* at, const T& v) {
  std::memcpy(at, &v, sizeof(T));
  return at + sizeof(T);
}
std::byte* write3(std::byte* at, const dem::Vec3d& v) {
  std::memcpy(at, v.data(), 3 * sizeof(double));
  return at + 3 * sizeof(double);
}

}  // namespace

void pack(const Bundle& b, std::size_t k, Bytes& out) {
  const dem::ParticleStore& p = b.particles;
  const std::uint32_t h0 = b.history_start[k], h1 = b.history_start[k + 1];
  const std::size_t start = out.size();
  out.resize(start + kRecordFixed + sizeof(std::uint32_t) + (h1 - h0) * kHistoryRecord);
  std::byte* at = out.data() + start;
  at = write(at, b.global_slot[k]);
  at = write(at, p.id[k]);
  at = write(at, p.species[k]);
  for (const auto* v :
       {&p.position, &p.velocity, &p.omega, &p.force, &p.torque, &b.wall_history, &b.ref_position})
    at = write3(at, (*v)[k]);
  for (const auto* v : {&p.radius, &p.inv_mass, &p.inv_inertia, &p.target_radius, &p.mass,
                        &p.inertia, &b.ref_radius})
    at = write(at, (*v)[k]);
  at = write(at, h1 - h0);
  for (std::uint32_t h = h0; h < h1; ++h) {
    at = write(at, b.history_partner[h]);
    at = write3(at, b.history[h]);
  }
}

void unpack(std::span<const std::byte> bytes, Bundle& out) {
  Reader r{bytes};
  dem::ParticleStore& p = out.particles;
  while (r.at < bytes.size()) {
    out.global_slot.push_back(r.get<std::uint64_t>());
    p.id.push_back(r.get<std::uint64_t>());
    p.species.push_back(r.get<std::uint32_t>());
    for (auto* v : {&p.position, &p.velocity, &p.omega, &p.force, &p.torque, &out.wall_history,
                    &out.ref_position})
      v->push_back(r.get3());
    for (auto* v : {&p.radius, &p.inv_mass, &p.inv_inertia, &p.target_radius, &p.mass, &p.inertia,
                    &out.ref_radius})
      v->push_back(r.get<double>());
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
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t x, std::uint32_t y) { return b.global_slot[x] < b.global_slot[y]; });
  if (std::is_sorted(order.begin(), order.end())) return order;
  Bundle sorted;
  append(sorted, b, order);
  b = std::move(sorted);
  return order;
}

void file_histories(Bundle& b, const dem::NeighborState& list,
                    std::span<const std::uint8_t> owned) {
  const std::size_t n = b.size();
  const dem::ParticleStore& p = b.particles;
  // (owner end, partner id, history oriented from the owner end), sorted by end then partner.
  struct Filed {
    std::uint32_t k;
    std::uint64_t partner;
    dem::Vec3d h;
  };
  std::vector<Filed> filed;
  for (std::size_t q = 0; q < list.pairs.size(); ++q) {
    const Pair& pr = list.pairs[q];
    const dem::Vec3d& h = list.history[q];
    if (all_zero_bits(h)) continue;
    if (owned[pr.i]) filed.push_back({pr.i, p.id[pr.j], h});
    if (owned[pr.j]) filed.push_back({pr.j, p.id[pr.i], -h});
  }
  std::sort(filed.begin(), filed.end(), [](const Filed& a, const Filed& c) {
    return a.k != c.k ? a.k < c.k : a.partner < c.partner;
  });
  b.history_start.assign(n + 1, 0);
  b.history_partner.resize(filed.size());
  b.history.resize(filed.size());
  for (std::size_t f = 0; f < filed.size(); ++f) {
    ++b.history_start[filed[f].k + 1];
    b.history_partner[f] = filed[f].partner;
    b.history[f] = filed[f].h;
  }
  std::partial_sum(b.history_start.begin(), b.history_start.end(), b.history_start.begin());
}

void apply_histories(const Bundle& b, dem::NeighborState& list) {
  const dem::ParticleStore& p = b.particles;
  list.history.resize(list.pairs.size());
  for (std::size_t q = 0; q < list.pairs.size(); ++q) {
    const Pair& pr = list.pairs[q];
    if (const dem::Vec3d* h = b.find_history(pr.i, p.id[pr.j])) {
      list.history[q] = *h;
    } else if (const dem::Vec3d* g = b.find_history(pr.j, p.id[pr.i])) {
      list.history[q] = -*g;
    } else {
      list.history[q] = dem::Vec3d::Zero();
    }
  }
}

}  // namespace mgcd::dist
