#include "mgcd/dist/migrate.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mgcd::dist {

namespace {

Bundle merge_sorted(const Bundle& a, std::span<const std::uint32_t> a_ks, const Bundle& b,
                    std::vector<std::uint32_t>& a_at, std::vector<std::uint32_t>& b_at);

std::uint64_t sent_to_others(const Comm& comm, const std::vector<Bytes>& to) {
  std::uint64_t s = 0;
  for (std::size_t r = 0; r < to.size(); ++r)
    if (static_cast<int>(r) != comm.rank()) s += to[r].size();
  return s;
}

}  // namespace

Bundle migrate(const Comm& comm, const BrickGrid& grid, const Bundle& mine,
               std::uint64_t* bytes_sent) {
  std::vector<std::uint32_t> all(mine.size());
  std::iota(all.begin(), all.end(), 0u);
  return migrate(comm, grid, mine, all, bytes_sent);
}

Bundle migrate(const Comm& comm, const BrickGrid& grid, const Bundle& from,
               std::span<const std::uint32_t> ks, std::uint64_t* bytes_sent) {
  if (grid.ranks() != comm.size())
    throw std::invalid_argument("mgcd::dist: the grid has " + std::to_string(grid.ranks()) +
                                " bricks for " + std::to_string(comm.size()) + " ranks");
  // The particles that stay are copied array by array; only those that leave are packed (at a
  // build most stay: at one rank all of them).
  std::vector<Bytes> to(static_cast<std::size_t>(comm.size()));
  std::vector<std::uint32_t> stay;
  stay.reserve(ks.size());
  for (std::uint32_t k : ks) {
    const int r = grid.owner(from.particles.position[k]);
    if (r == comm.rank())
      stay.push_back(k);
    else
      pack(from, k, to[static_cast<std::size_t>(r)]);
  }
  if (bytes_sent != nullptr) *bytes_sent += sent_to_others(comm, to);
  const Bytes got = comm.exchange(to);
  // The arrivals (a few) sorted, then merged with the staying ones in slot order (they are in
  // it between renumberings; a renumbering's new slots need a sort of their indices).
  Bundle arrived;
  unpack(got, arrived);
  (void)sort_by_slot(arrived);
  const auto by_slot = [&](std::uint32_t x, std::uint32_t y) {
    return from.global_slot[x] < from.global_slot[y];
  };
  if (!std::is_sorted(stay.begin(), stay.end(), by_slot))
    std::sort(stay.begin(), stay.end(), by_slot);
  std::vector<std::uint32_t> stay_at, arrived_at;
  return merge_sorted(from, stay, arrived, stay_at, arrived_at);
}

std::uint64_t HaloPlan::ghosts_sent() const noexcept {
  std::uint64_t s = 0;
  for (const auto& v : send) s += v.size();
  return s;
}

Bundle gather_ghosts(const Comm& comm, const BrickGrid& grid, const Bundle& owned, double w,
                     HaloPlan& plan, std::uint64_t* bytes_sent) {
  const std::vector<double> widths(owned.size(), w);
  return gather_ghosts(comm, grid, owned, widths, plan, bytes_sent);
}

Bundle gather_ghosts(const Comm& comm, const BrickGrid& grid, const Bundle& owned,
                     std::span<const double> widths, HaloPlan& plan, std::uint64_t* bytes_sent) {
  if (widths.size() != owned.size())
    throw std::invalid_argument("mgcd::dist: " + std::to_string(widths.size()) +
                                " shell widths for " + std::to_string(owned.size()) +
                                " owned particles");
  GhostTargets t;
  std::vector<int> ranks;
  for (std::size_t k = 0; k < owned.size(); ++k) {
    grid.ghost_ranks(owned.particles.position[k], widths[k], ranks);
    t.ranks.insert(t.ranks.end(), ranks.begin(), ranks.end());
    t.start.push_back(static_cast<std::uint32_t>(t.ranks.size()));
  }
  return gather_ghosts(comm, owned, t, plan, bytes_sent);
}

Bundle gather_ghosts(const Comm& comm, const Bundle& owned, const GhostTargets& targets,
                     HaloPlan& plan, std::uint64_t* bytes_sent) {
  if (targets.start.size() != owned.size() + 1)
    throw std::invalid_argument("mgcd::dist: ghost targets for " +
                                std::to_string(targets.start.size() - 1) + " particles, " +
                                std::to_string(owned.size()) + " owned");
  plan.send.assign(static_cast<std::size_t>(comm.size()), {});
  std::vector<Bytes> to(static_cast<std::size_t>(comm.size()));
  for (std::size_t k = 0; k < owned.size(); ++k)
    for (std::uint32_t q = targets.start[k]; q < targets.start[k + 1]; ++q) {
      const auto r = static_cast<std::size_t>(targets.ranks[q]);
      plan.send[r].push_back(static_cast<std::uint32_t>(k));
      pack_ghost(owned, k, to[r]);
    }
  if (bytes_sent != nullptr) *bytes_sent += sent_to_others(comm, to);
  std::vector<std::size_t> counts;
  const Bytes got = comm.exchange(to, &counts);
  Bundle ghosts;
  plan.from_count.assign(counts.size(), 0);
  std::size_t at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    const std::size_t before = ghosts.size();
    unpack(std::span<const std::byte>(got).subspan(at, counts[r]), ghosts);
    plan.from_count[r] = ghosts.size() - before;
    at += counts[r];
  }
  plan.received_at = sort_by_slot(ghosts);
  plan.updated.resize(ghosts.size());
  std::iota(plan.updated.begin(), plan.updated.end(), 0u);
  return ghosts;
}

std::uint64_t update_ghosts(const Comm& comm, HaloPlan& plan,
                            const std::vector<std::uint32_t>& owned,
                            const std::vector<std::uint32_t>& ghost, dem::ParticleStore& local,
                            bool radius) {
  const std::size_t record = halo_bytes(radius);
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<std::size_t> sent(ranks), from(ranks);
  std::uint64_t to_others = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    sent[r] = plan.send[r].size() * record;
    from[r] = plan.from_count[r] * record;
    if (static_cast<int>(r) != comm.rank()) to_others += sent[r];
  }
  Bytes& out = plan.send_buffer;
  out.resize(plan.ghosts_sent() * record);
  std::byte* at = out.data();
  for (std::size_t r = 0; r < ranks; ++r)
    for (std::uint32_t k : plan.send[r]) {
      const std::uint32_t s = owned[k];
      for (const auto* v : {&local.position, &local.velocity, &local.omega}) {
        std::memcpy(at, (*v)[s].data(), 3 * sizeof(double));
        at += 3 * sizeof(double);
      }
      if (radius) {
        std::memcpy(at, &local.radius[s], sizeof(double));
        at += sizeof(double);
      }
    }
  comm.exchange_known(out, sent, from, plan.receive_buffer);
  const Bytes& got = plan.receive_buffer;
  if (got.size() != plan.received_at.size() * record)
    throw std::runtime_error("mgcd::dist: a ghost update of the wrong size (the plans disagree)");
  for (std::size_t q = 0; q < plan.updated.size(); ++q) {
    const std::byte* at = got.data() + std::size_t{plan.received_at[q]} * record;
    const std::uint32_t s = ghost[plan.updated[q]];
    for (auto* v : {&local.position, &local.velocity, &local.omega}) {
      std::memcpy((*v)[s].data(), at, 3 * sizeof(double));
      at += 3 * sizeof(double);
    }
    if (radius) std::memcpy(&local.radius[s], at, sizeof(double));
  }
  return to_others;
}

void prune_halo(const Comm& comm, HaloPlan& plan, std::span<const std::uint8_t> used) {
  if (plan.received_at.size() != plan.updated.size() ||
      (!plan.updated.empty() && plan.updated.back() >= used.size()))
    throw std::invalid_argument("mgcd::dist: prune_halo: " + std::to_string(used.size()) +
                                " flags for a plan of " + std::to_string(plan.updated.size()) +
                                " updated ghosts");
  const auto ranks = static_cast<std::size_t>(comm.size());
  // Records arrive in rank order: rank r's are [first[r], first[r + 1]).
  std::vector<std::size_t> first(ranks + 1, 0), sent(ranks), from(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    first[r + 1] = first[r] + plan.from_count[r];
    sent[r] = (plan.from_count[r] + 7) / 8;
    from[r] = (plan.send[r].size() + 7) / 8;
  }
  std::vector<std::uint8_t> keep(first.back(), 0);
  for (std::size_t q = 0; q < plan.updated.size(); ++q)
    keep[plan.received_at[q]] = used[plan.updated[q]] != 0;
  Bytes masks(std::accumulate(sent.begin(), sent.end(), std::size_t{0}), std::byte{0});
  std::size_t byte = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    for (std::size_t i = 0; i < plan.from_count[r]; ++i)
      if (keep[first[r] + i]) masks[byte + i / 8] |= std::byte{1} << (i % 8);
    byte += sent[r];
  }
  Bytes theirs;
  comm.exchange_known(masks, sent, from, theirs);
  // The owner's side: only the records the receiver reads.
  byte = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    std::vector<std::uint32_t>& s = plan.send[r];
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if ((theirs[byte + i / 8] & (std::byte{1} << (i % 8))) != std::byte{0}) s[n++] = s[i];
    s.resize(n);
    byte += from[r];
  }
  // The receiver's side: the kept records renumbered in arrival order.
  std::vector<std::uint32_t> renumbered(keep.size(), 0);
  std::uint32_t next = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    const std::uint32_t before = next;
    for (std::size_t i = first[r]; i < first[r + 1]; ++i)
      if (keep[i]) renumbered[i] = next++;
    plan.from_count[r] = next - before;
  }
  std::size_t n = 0;
  for (std::size_t q = 0; q < plan.updated.size(); ++q)
    if (used[plan.updated[q]] != 0) {
      plan.updated[n] = plan.updated[q];
      plan.received_at[n++] = renumbered[plan.received_at[q]];
    }
  plan.updated.resize(n);
  plan.received_at.resize(n);
}

namespace {

// The records a[a_ks[0]], a[a_ks[1]], ... and all of b, each in increasing global slot, merged
// in increasing global slot: the places first (a_at[q], b_at[q]: where a_ks[q] and b's q-th
// went), then each array scattered at once, then the filed histories run by run.
Bundle merge_sorted(const Bundle& a, std::span<const std::uint32_t> a_ks, const Bundle& b,
                    std::vector<std::uint32_t>& a_at, std::vector<std::uint32_t>& b_at) {
  const std::size_t na = a_ks.size(), nb = b.size(), n = na + nb;
  a_at.clear();
  b_at.clear();
  a_at.reserve(na);
  b_at.reserve(nb);
  std::size_t p = 0, q = 0;
  for (std::uint32_t at = 0; at < n; ++at) {
    const bool take_a = q == nb || (p < na && a.global_slot[a_ks[p]] < b.global_slot[q]);
    if (!take_a && p < na && a.global_slot[a_ks[p]] == b.global_slot[q])
      throw std::runtime_error("mgcd::dist: two records of the particle of global slot " +
                               std::to_string(b.global_slot[q]) +
                               " on one rank (owned and a ghost, or sent twice)");
    (take_a ? a_at : b_at).push_back(at);
    (take_a ? p : q) += 1;
  }
  Bundle out;
  for_each_array(
      [&](auto& to, const auto& from_a, const auto& from_b) {
        to.resize(n);
        for (std::size_t k = 0; k < na; ++k) to[a_at[k]] = from_a[a_ks[k]];
        for (std::size_t k = 0; k < nb; ++k) to[b_at[k]] = from_b[k];
      },
      out, a, b);
  out.history_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < na; ++k)
    out.history_start[a_at[k] + 1] = a.history_start[a_ks[k] + 1] - a.history_start[a_ks[k]];
  for (std::size_t k = 0; k < nb; ++k)
    out.history_start[b_at[k] + 1] = b.history_start[k + 1] - b.history_start[k];
  std::partial_sum(out.history_start.begin(), out.history_start.end(), out.history_start.begin());
  out.history_partner.resize(out.history_start.back());
  out.history.resize(out.history_start.back());
  auto copy_run = [&out](const Bundle& from, std::uint32_t k, std::uint32_t at) {
    const std::uint32_t h0 = from.history_start[k], h1 = from.history_start[k + 1];
    std::copy(from.history_partner.begin() + h0, from.history_partner.begin() + h1,
              out.history_partner.begin() + out.history_start[at]);
    std::copy(from.history.begin() + h0, from.history.begin() + h1,
              out.history.begin() + out.history_start[at]);
  };
  for (std::size_t k = 0; k < na; ++k) copy_run(a, a_ks[k], a_at[k]);
  for (std::size_t k = 0; k < nb; ++k) copy_run(b, static_cast<std::uint32_t>(k), b_at[k]);
  return out;
}

}  // namespace

LocalView merge_local(const Bundle& owned, const Bundle& ghosts) {
  LocalView v;
  std::vector<std::uint32_t> all(owned.size());
  std::iota(all.begin(), all.end(), 0u);
  v.local = merge_sorted(owned, all, ghosts, v.owned_at, v.ghost_at);
  v.is_owned.assign(v.local.size(), 0);
  for (std::uint32_t at : v.owned_at) v.is_owned[at] = 1;
  return v;
}

}  // namespace mgcd::dist
