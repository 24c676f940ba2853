// The only file of the project that includes mpi.h.
#include "mgcd/dist/comm.hpp"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace mgcd::dist {

namespace {

int count_of(std::size_t bytes, const char* what) {
  if (bytes > static_cast<std::size_t>(INT_MAX))
    throw std::length_error(std::string("mgcd::dist: ") + what + " of " + std::to_string(bytes) +
                            " bytes is more than one MPI message can count (2^31 - 1)");
  return static_cast<int>(bytes);
}

// Displacements from counts; the total must be countable too.
std::vector<int> displacements(const std::vector<int>& counts, const char* what) {
  std::vector<int> d(counts.size(), 0);
  std::size_t at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    d[r] = count_of(at, what);
    at += static_cast<std::size_t>(counts[r]);
  }
  (void)count_of(at, what);
  return d;
}

// Wall time inside this process's collectives (the outermost call of a nested one counts).
std::atomic<std::int64_t> g_collective_ns{0};
thread_local int t_depth = 0;

class Timed {
 public:
  Timed() noexcept : start_(std::chrono::steady_clock::now()) { ++t_depth; }
  ~Timed() {
    if (--t_depth == 0)
      g_collective_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now() - start_)
                             .count();
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

double Comm::seconds_in_collectives() noexcept {
  return 1e-9 * static_cast<double>(g_collective_ns.load());
}

bool launched_by_mpi() noexcept {
  // OpenMPI's mpirun, MPICH / Intel MPI (Hydra: PMI_RANK), PMIx launchers (srun --mpi=pmix,
  // prterun). Not SLURM_PROCID: a batch script's own shell has it too.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMI_SIZE", "PMIX_RANK"})
    if (const char* s = std::getenv(v); s != nullptr && *s != '\0') return true;
  return false;
}

Runtime::Runtime(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
}

Runtime::Runtime() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
}

Runtime::~Runtime() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

Comm Comm::world() {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return Comm(rank, size);
}

double Comm::max(double v) const {
  const Timed timed;
  double out = v;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

int Comm::max(int v) const {
  const Timed timed;
  int out = v;
  MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

double Comm::min(double v) const {
  const Timed timed;
  double out = v;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return out;
}

std::uint64_t Comm::sum(std::uint64_t v) const {
  const Timed timed;
  std::uint64_t out = v;
  MPI_Allreduce(&v, &out, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

void Comm::sum(std::span<std::uint64_t> values) const {
  const Timed timed;
  if (values.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, values.data(), count_of(values.size(), "a sum"), MPI_UINT64_T,
                MPI_SUM, MPI_COMM_WORLD);
}

void Comm::barrier() const {
  const Timed timed;
  MPI_Barrier(MPI_COMM_WORLD);
}

Bytes Comm::allgather(std::span<const std::byte> mine, std::vector<std::size_t>* counts) const {
  const Timed timed;
  int n = count_of(mine.size(), "a gather");
  std::vector<int> c(static_cast<std::size_t>(size_), 0);
  MPI_Allgather(&n, 1, MPI_INT, c.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const std::vector<int> d = displacements(c, "a gather");
  Bytes out(static_cast<std::size_t>(d.back()) + static_cast<std::size_t>(c.back()));
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, out.data(), c.data(), d.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  if (counts != nullptr) counts->assign(c.begin(), c.end());
  return out;
}

Bytes Comm::gather(std::span<const std::byte> mine, int root,
                   std::vector<std::size_t>* counts) const {
  const Timed timed;
  int n = count_of(mine.size(), "a gather");
  std::vector<int> c(static_cast<std::size_t>(size_), 0);
  MPI_Gather(&n, 1, MPI_INT, c.data(), 1, MPI_INT, root, MPI_COMM_WORLD);
  Bytes out;
  std::vector<int> d(c.size(), 0);
  if (rank_ == root) {
    d = displacements(c, "a gather");
    out.resize(static_cast<std::size_t>(d.back()) + static_cast<std::size_t>(c.back()));
    if (counts != nullptr) counts->assign(c.begin(), c.end());
  }
  MPI_Gatherv(mine.data(), n, MPI_BYTE, out.data(), c.data(), d.data(), MPI_BYTE, root,
              MPI_COMM_WORLD);
  return out;
}

void Comm::broadcast(Bytes& bytes, int root) const {
  const Timed timed;
  // The size first, as a 64-bit count; the bytes in one message (countable: checked on root,
  // where the size is known, before anything is sent).
  std::uint64_t n = bytes.size();
  if (rank_ == root) (void)count_of(bytes.size(), "a broadcast");
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  if (rank_ != root) bytes.assign(static_cast<std::size_t>(n), std::byte{0});
  if (n > 0) MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_BYTE, root, MPI_COMM_WORLD);
}

Comm::Agreement Comm::agree(const std::string& mine) const {
  const Timed timed;
  std::vector<std::size_t> counts;
  const Bytes all = allgather(std::as_bytes(std::span(mine.data(), mine.size())), &counts);
  std::size_t at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    if (counts[r] > 0)
      return {static_cast<int>(r),
              std::string(reinterpret_cast<const char*>(all.data() + at), counts[r])};
    at += counts[r];
  }
  return {};
}

Bytes Comm::allgather_same(std::span<const std::byte> mine) const {
  const Timed timed;
  const int n = count_of(mine.size(), "a gather");
  Bytes out(mine.size() * static_cast<std::size_t>(size_));
  (void)count_of(out.size(), "a gather");
  MPI_Allgather(mine.data(), n, MPI_BYTE, out.data(), n, MPI_BYTE, MPI_COMM_WORLD);
  return out;
}

void Comm::exchange_known(std::span<const std::byte> send, const std::vector<std::size_t>& sent,
                          const std::vector<std::size_t>& from, Bytes& into) const {
  const Timed timed;
  const auto ranks = static_cast<std::size_t>(size_);
  if (sent.size() != ranks || from.size() != ranks)
    throw std::invalid_argument("mgcd::dist: exchange needs one count per rank each way");
  std::vector<int> sc(ranks), rc(ranks);
  std::size_t total = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    sc[r] = count_of(sent[r], "a message");
    rc[r] = count_of(from[r], "a message");
    total += sent[r];
  }
  if (total != send.size())
    throw std::invalid_argument("mgcd::dist: an exchange's counts do not add up to its buffer");
  alltoallv_into(send, sc, rc, into);
}

Bytes Comm::exchange(const std::vector<Bytes>& to, std::vector<std::size_t>* counts) const {
  const Timed timed;
  if (to.size() != static_cast<std::size_t>(size_))
    throw std::invalid_argument("mgcd::dist: exchange needs one buffer per rank");
  std::vector<int> sc(to.size()), rc(to.size(), 0);
  for (std::size_t r = 0; r < to.size(); ++r) sc[r] = count_of(to[r].size(), "a message");
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, MPI_COMM_WORLD);
  if (counts != nullptr) counts->assign(rc.begin(), rc.end());
  return alltoallv(to, sc, rc);
}

Bytes Comm::alltoallv(const std::vector<Bytes>& to, const std::vector<int>& sc,
                      const std::vector<int>& rc) const {
  const std::vector<int> sd = displacements(sc, "a send");
  Bytes send(static_cast<std::size_t>(sd.back()) + static_cast<std::size_t>(sc.back()));
  for (std::size_t r = 0; r < to.size(); ++r)
    if (!to[r].empty()) std::memcpy(send.data() + sd[r], to[r].data(), to[r].size());
  Bytes out;
  alltoallv_into(send, sc, rc, out);
  return out;
}

void Comm::alltoallv_into(std::span<const std::byte> send, const std::vector<int>& sc,
                          const std::vector<int>& rc, Bytes& into) const {
  const std::vector<int> sd = displacements(sc, "a send"), rd = displacements(rc, "a receive");
  into.resize(static_cast<std::size_t>(rd.back()) + static_cast<std::size_t>(rc.back()));
  MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_BYTE, into.data(), rc.data(), rd.data(),
                MPI_BYTE, MPI_COMM_WORLD);
}

void Comm::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();  // (MPI_Abort does not return)
}

}  // namespace mgcd::dist
