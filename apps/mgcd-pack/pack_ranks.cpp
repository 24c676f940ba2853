#include "pack_ranks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <span>
#include <utility>

#include "mgcd/dist/comm.hpp"
#include "mgcd/dist/distributed_simulation.hpp"

namespace mgcd::apps {

namespace {

class RankGroup final : public RunGroup {
 public:
  RankGroup() : comm_(dist::Comm::world()) {}
  [[nodiscard]] bool root() const noexcept override { return comm_.rank() == 0; }
  [[nodiscard]] int size() const noexcept override { return comm_.size(); }

  void together(const std::function<void()>& f) override {
    bool failed = false;
    std::string message;
    try {
      f();
    } catch (const std::exception& e) {
      failed = true;
      message = e.what();
    } catch (...) {
      failed = true;
    }
    if (failed && message.empty()) message = "an error without a message";
    const dist::Comm::Agreement a = comm_.agree(message);
    if (!a.failed()) return;
    // Rank 0 prints the one line before any rank leaves: mpirun ends the whole job when the
    // first rank exits with an error code, and had killed rank 0 before its line was out.
    if (root()) {
      (void)report_error("mgcd-pack", a.rank == 0 ? a.message
                                                  : fmt::format("rank {}: {}", a.rank, a.message));
      std::fflush(stderr);
    }
    comm_.barrier();
    throw ReportedElsewhere();
  }

  [[nodiscard]] int agree_stop(int mine) override { return comm_.max(mine); }

  [[nodiscard]] std::string from_root(std::string text) override {
    dist::Bytes b(text.size());
    if (!text.empty()) std::memcpy(b.data(), text.data(), text.size());
    comm_.broadcast(b);
    return std::string(reinterpret_cast<const char*>(b.data()), b.size());
  }

  void fail_alone(const std::exception& e) override {
    (void)report_error("mgcd-pack",
                       fmt::format("rank {} of {}: {}", comm_.rank(), comm_.size(), e.what()));
    std::fflush(stderr);
    comm_.abort(kExitError);
  }

  [[nodiscard]] const dist::Comm& comm() const noexcept { return comm_; }

 private:
  dist::Runtime mpi_;  // first: MPI lives as long as the group
  dist::Comm comm_;
};

// What the Eq. 17 density needs of an owned particle, gathered to rank 0.
struct BedRecord {
  std::uint64_t slot = 0;
  double x = 0.0, y = 0.0, z = 0.0, r = 0.0;
  std::uint64_t contacts = 0;
};

class RankEngine final : public PackEngine {
 public:
  RankEngine(const dist::Comm& comm, const dem::DemParams& params,
             const dem::SimulationState& whole, dist::GridDims dims,
             std::vector<std::string> warnings)
      : comm_(comm),
        run_(comm, params, whole, dims),
        warnings_(std::move(warnings)),
        builds_at_start_(run_.local().rebuilds()) {
    const auto& owned = run_.owned();
    particles_ = comm_.sum(static_cast<std::uint64_t>(std::count(owned.begin(), owned.end(), 1)));
  }

  [[nodiscard]] const dem::Simulation& sim() const override { return run_.local(); }
  void step() override {
    (void)run_.step();
    if (gathered_) {
      whole_ = {};
      gathered_ = false;
    }
  }
  void end_settled(std::string message) override { run_.end_settled(std::move(message)); }
  void reset_seconds() override { run_.reset_seconds(); }
  [[nodiscard]] std::uint64_t particles() const override { return particles_; }
  [[nodiscard]] const std::vector<std::string>& warnings() const override { return warnings_; }
  [[nodiscard]] bool levels_ready() const override {
    return run_.local().rebuilds() > builds_at_start_;
  }

  [[nodiscard]] dem::BedDensity bed_density(double below_top) override {
    const dem::Simulation& s = run_.local();
    const std::vector<std::uint8_t>& owned = run_.owned();
    const std::vector<std::uint64_t>& slot = run_.global_slot();
    const std::vector<std::uint32_t> contacts = s.coordination();
    const dem::ParticleStore& p = s.particles();
    std::vector<BedRecord> mine;
    for (std::size_t k = 0; k < owned.size(); ++k)
      if (owned[k] != 0)
        mine.push_back({slot[k], p.position[k].x(), p.position[k].y(), p.position[k].z(),
                        p.radius[k], contacts[k]});
    const dist::Bytes all = comm_.gather(std::as_bytes(std::span(mine)));
    if (comm_.rank() != 0) return {};
    std::vector<BedRecord> bed(all.size() / sizeof(BedRecord));
    if (!bed.empty()) std::memcpy(bed.data(), all.data(), bed.size() * sizeof(BedRecord));
    std::sort(bed.begin(), bed.end(),
              [](const BedRecord& a, const BedRecord& b) { return a.slot < b.slot; });
    // The one-process slot order: the density's sums add in the same order, to the same bits.
    dem::ParticleStore whole;
    whole.resize(bed.size());
    std::vector<std::uint32_t> coordination(bed.size());
    for (std::size_t k = 0; k < bed.size(); ++k) {
      whole.position[k] = dem::Vec3d(bed[k].x, bed[k].y, bed[k].z);
      whole.radius[k] = bed[k].r;
      coordination[k] = static_cast<std::uint32_t>(bed[k].contacts);
    }
    return dem::bed_density(whole, s.box(), coordination, below_top);
  }

  [[nodiscard]] const dem::SimulationState* whole_state() override {
    if (!gathered_) {
      whole_ = run_.gather_to_root();
      gathered_ = true;
    }
    return comm_.rank() == 0 ? &whole_ : nullptr;
  }

  [[nodiscard]] io::SeriesOptions series_options(io::SeriesOptions o) const override {
    o.piece = comm_.rank();
    o.pieces = comm_.size();
    return o;
  }

  void write_frame(io::VtuSeries& series, RunGroup& group) override {
    if (comm_.size() == 1) {
      group.together([&] { series.write_frame(run_.local()); });
      return;
    }
    // Every piece complete before rank 0 lists the frame.
    group.together([&] { series.write_piece(run_.local(), run_.owned()); });
    group.together([&] { series.list_pieces(); });
  }

  [[nodiscard]] std::optional<RanksRecord> ranks_record() override {
    const dist::CommStats& c = run_.comm_stats();
    const std::optional<std::uint64_t> rss = peak_rss_bytes();
    std::array<std::uint64_t, 6> v{c.ghost_steps,   c.owned_steps,   c.ghost_bytes,
                                   c.migrate_bytes, rss.value_or(0), rss ? 0u : 1u};
    comm_.sum(v);
    RanksRecord r;
    r.ranks = comm_.size();
    r.grid = run_.grid().dims();
    const double steps = static_cast<double>(c.steps);
    r.ghost_fraction = v[1] > 0 ? static_cast<double>(v[0]) / static_cast<double>(v[1]) : 0.0;
    r.ghost_bytes_per_step = steps > 0 ? static_cast<double>(v[2]) / steps : 0.0;
    r.migrate_bytes_per_step = steps > 0 ? static_cast<double>(v[3]) / steps : 0.0;
    if (v[5] == 0) r.peak_rss_bytes_all_ranks = v[4];
    r.balances = c.balances;  // (every rank moves the cuts together)
    for (int a = 0; a < 3; ++a) r.cuts[static_cast<std::size_t>(a)] = run_.grid().cuts(a);
    const dist::CommStats::CollectiveSeconds& w = c.in_collectives;
    const std::array<double, 4> mine{w.ghosts, w.rebuild_test, w.figures, w.builds};
    r.wait_seconds = comm_.allgather_values(std::span<const std::array<double, 4>>(&mine, 1));
    return r;
  }

 private:
  dist::Comm comm_;
  dist::DistributedSimulation run_;
  std::vector<std::string> warnings_;
  std::uint64_t builds_at_start_ = 0;
  std::uint64_t particles_ = 0;
  dem::SimulationState whole_;  ///< Gathered on rank 0 since the last step (gathered_).
  bool gathered_ = false;
};

}  // namespace

std::unique_ptr<RunGroup> open_rank_group(const PackOptions& o) {
  if (o.decomposition.empty() && !dist::launched_by_mpi()) return nullptr;
  return std::make_unique<RankGroup>();
}

std::unique_ptr<PackEngine> start_rank_engine(RunGroup& group, const PackOptions& o,
                                              const io::Scenario& sc,
                                              std::optional<io::Checkpoint>& checkpoint) {
  const dist::Comm& comm = static_cast<RankGroup&>(group).comm();
  dist::GridDims dims{0, 0, 0};
  group.together([&] {
    std::string error;
    dims = dist::parse_decomposition(o.decomposition.empty() ? "auto" : o.decomposition, error);
    if (!error.empty()) throw AppError(fmt::format("--decomposition: {}", error));
    if (dims != dist::GridDims{0, 0, 0} && dims[0] * dims[1] * dims[2] != comm.size())
      throw AppError(fmt::format("--decomposition {} has {} bricks for {} rank{} (mpirun -np)",
                                 o.decomposition, dims[0] * dims[1] * dims[2], comm.size(),
                                 comm.size() == 1 ? "" : "s"));
  });
  // Rank 0's start, checked as one process checks it: a fresh start is primed by one
  // process's first build (the state the ranks split carries a built list).
  dem::SimulationState whole;
  std::vector<std::string> warnings;
  group.together([&] {
    if (!group.root()) return;
    const dem::Simulation first = make_simulation(o, sc, checkpoint);
    warnings = first.warnings();
    whole = first.state();
  });
  std::unique_ptr<PackEngine> engine;
  group.together([&] {
    engine = std::make_unique<RankEngine>(comm, sc.params, whole, dims, std::move(warnings));
  });
  return engine;
}

}  // namespace mgcd::apps
