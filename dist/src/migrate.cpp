#include "mgcd/dist/migrate.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mgcd::dist {

namespace {

std::uint64_t sent_to_others(const Comm& comm, const std::vector<Bytes>& to) {
  std::uint64_t s = 0;
  for (std::size_t r = 0; r < to.size(); ++r)
    if (static_cast<int>(r) != comm.rank()) s += to[r].size();
  return s;
}

}  // namespace

Bundle migrate(const Comm& comm, const BrickGrid& grid, const Bundle& mine,
               std::uint64_t* bytes_sent) {
  if (grid.ranks() != comm.size())
    throw std::invalid_argument("mgcd::dist: the grid has " + std::to_string(grid.ranks()) +
                                " bricks for " + std::to_string(comm.size()) + " ranks");
  // The particles that stay are copied array by array; only those that leave are packed (at a
  // build most stay: at one rank all of them).
  std::vector<Bytes> to(static_cast<std::size_t>(comm.size()));
  std::vector<std::uint32_t> stay;
  stay.reserve(mine.size());
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const int r = grid.owner(mine.particles.position[k]);
    if (r == comm.rank())
      stay.push_back(static_cast<std::uint32_t>(k));
    else
      pack(mine, k, to[static_cast<std::size_t>(r)]);
  }
  if (bytes_sent != nullptr) *bytes_sent += sent_to_others(comm, to);
  const Bytes got = comm.exchange(to);
  Bundle out;
  append(out, mine, stay);
  unpack(got, out);
  (void)sort_by_slot(out);
  return out;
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
      pack(owned, k, to[r]);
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
  return ghosts;
}

std::uint64_t update_ghosts(const Comm& comm, HaloPlan& plan,
                            const std::vector<std::uint32_t>& owned,
                            const std::vector<std::uint32_t>& ghost, dem::ParticleStore& local) {
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<std::size_t> sent(ranks), from(ranks);
  std::uint64_t to_others = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    sent[r] = plan.send[r].size() * kHaloBytes;
    from[r] = plan.from_count[r] * kHaloBytes;
    if (static_cast<int>(r) != comm.rank()) to_others += sent[r];
  }
  Bytes& out = plan.send_buffer;
  out.resize(plan.ghosts_sent() * kHaloBytes);
  std::byte* at = out.data();
  for (std::size_t r = 0; r < ranks; ++r)
    for (std::uint32_t k : plan.send[r]) {
      const std::uint32_t s = owned[k];
      for (const auto* v : {&local.position, &local.velocity, &local.omega}) {
        std::memcpy(at, (*v)[s].data(), 3 * sizeof(double));
        at += 3 * sizeof(double);
      }
      std::memcpy(at, &local.radius[s], sizeof(double));
      at += sizeof(double);
    }
  comm.exchange_known(out, sent, from, plan.receive_buffer);
  const Bytes& got = plan.receive_buffer;
  if (got.size() != plan.received_at.size() * kHaloBytes)
    throw std::runtime_error("mgcd::dist: a ghost update of the wrong size (the plans disagree)");
  for (std::size_t g = 0; g < ghost.size(); ++g) {
    const std::byte* at = got.data() + std::size_t{plan.received_at[g]} * kHaloBytes;
    const std::uint32_t s = ghost[g];
    for (auto* v : {&local.position, &local.velocity, &local.omega}) {
      std::memcpy((*v)[s].data(), at, 3 * sizeof(double));
      at += 3 * sizeof(double);
    }
    std::memcpy(&local.radius[s], at, sizeof(double));
  }
  return to_others;
}

LocalView merge_local(const Bundle& owned, const Bundle& ghosts) {
  // The places first (a merge of the two slot sequences), then each array scattered at once.
  LocalView v;
  const std::size_t n = owned.size() + ghosts.size();
  v.owned_at.reserve(owned.size());
  v.ghost_at.reserve(ghosts.size());
  v.is_owned.resize(n);
  std::size_t a = 0, b = 0;
  for (std::uint32_t at = 0; at < n; ++at) {
    const bool take_owned =
        b == ghosts.size() || (a < owned.size() && owned.global_slot[a] < ghosts.global_slot[b]);
    if (take_owned) {
      v.owned_at.push_back(at);
      ++a;
    } else {
      if (a < owned.size() && owned.global_slot[a] == ghosts.global_slot[b])
        throw std::runtime_error("mgcd::dist: a particle is both owned and a ghost here");
      v.ghost_at.push_back(at);
      ++b;
    }
    v.is_owned[at] = take_owned ? 1 : 0;
  }
  for_each_array(
      [&](auto& to, const auto& from_owned, const auto& from_ghosts) {
        to.resize(n);
        for (std::size_t k = 0; k < from_owned.size(); ++k) to[v.owned_at[k]] = from_owned[k];
        for (std::size_t k = 0; k < from_ghosts.size(); ++k) to[v.ghost_at[k]] = from_ghosts[k];
      },
      v.local, owned, ghosts);
  // The filed histories, run by run in the merged order.
  Bundle& l = v.local;
  l.history_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < owned.size(); ++k)
    l.history_start[v.owned_at[k] + 1] = owned.history_start[k + 1] - owned.history_start[k];
  for (std::size_t k = 0; k < ghosts.size(); ++k)
    l.history_start[v.ghost_at[k] + 1] = ghosts.history_start[k + 1] - ghosts.history_start[k];
  std::partial_sum(l.history_start.begin(), l.history_start.end(), l.history_start.begin());
  l.history_partner.resize(l.history_start.back());
  l.history.resize(l.history_start.back());
  auto copy_runs = [&l](const Bundle& from, const std::vector<std::uint32_t>& at) {
    for (std::size_t k = 0; k < from.size(); ++k) {
      const std::uint32_t h0 = from.history_start[k], h1 = from.history_start[k + 1];
      std::copy(from.history_partner.begin() + h0, from.history_partner.begin() + h1,
                l.history_partner.begin() + l.history_start[at[k]]);
      std::copy(from.history.begin() + h0, from.history.begin() + h1,
                l.history.begin() + l.history_start[at[k]]);
    }
  };
  copy_runs(owned, v.owned_at);
  copy_runs(ghosts, v.ghost_at);
  return v;
}

}  // namespace mgcd::dist
