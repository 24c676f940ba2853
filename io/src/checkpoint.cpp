#include "mgcd/io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "mgcd/core/assert.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/error.hpp"
#include "xxh64.hpp"

namespace mgcd::io {
namespace fs = std::filesystem;

namespace {

using dem::NeighborState;
using dem::PackingBox;
using dem::ParticleStore;
using dem::SimulationState;
using dem::Vec3d;

// A new field in the state must be saved too: these fail to compile until this file is told.
static_assert(sizeof(PackingBox) == 3 * sizeof(double), "PackingBox changed: update checkpoint");
static_assert(sizeof(ParticleStore) == 13 * sizeof(std::vector<double>),
              "ParticleStore changed: update the checkpoint format");
static_assert(sizeof(NeighborState) == 4 * sizeof(std::vector<double>) + 2 * sizeof(std::uint64_t),
              "NeighborState changed: update the checkpoint format");
static_assert(sizeof(SimulationState) == sizeof(std::uint64_t) + sizeof(PackingBox) +
                                             sizeof(ParticleStore) + sizeof(NeighborState) +
                                             sizeof(std::vector<Vec3d>),
              "SimulationState changed: update the checkpoint format");
static_assert(sizeof(Pair) == 12 && std::has_unique_object_representations_v<Pair>);
static_assert(sizeof(Vec3d) == 24);

constexpr std::array<char, 8> kMagic{'M', 'G', 'C', 'D', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr std::uint32_t kByteOrderSwapped = 0x04030201u;
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;
constexpr std::size_t kTrailerBytes = 8;
constexpr std::size_t kArrayHeaderBytes = 8 + 4;

std::string quoted(const fs::path& p) { return fmt::format("'{}'", p.string()); }

// The checksum: XXH64 with seed 0 (xxh64.hpp), over every byte before the trailer.
using Checksum = detail::Xxh64;

// --- writing ------------------------------------------------------------------------------

template <class T>
std::uint64_t array_bytes(const std::vector<T>& v) {
  return kArrayHeaderBytes + v.size() * sizeof(T);
}

class Writer {
 public:
  explicit Writer(AtomicFile& out) : out_(out) {}
  void bytes(const void* data, std::size_t n) {
    out_.write(data, n);
    sum_.update(data, n);
  }
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  template <class T>
  void array(const std::vector<T>& v) {
    value(std::uint64_t{v.size()});
    value(std::uint32_t{sizeof(T)});
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
  [[nodiscard]] std::uint64_t checksum() const noexcept { return sum_.digest(); }

 private:
  AtomicFile& out_;
  Checksum sum_;
};

// --- reading ------------------------------------------------------------------------------

class Reader {
 public:
  /// Reads `payload` bytes from `in`; the checksum starts with the `head` bytes already read.
  Reader(std::ifstream& in, const fs::path& path, std::uint64_t payload,
         const unsigned char* head, std::size_t head_bytes)
      : in_(in), path_(path), left_(payload) {
    sum_.update(head, head_bytes);
  }
  void bytes(void* data, std::size_t n) {
    if (n > left_) fail("inconsistent sizes: the arrays run past the payload");
    in_.read(static_cast<char*>(data), static_cast<std::streamsize>(n));
    if (in_.gcount() != static_cast<std::streamsize>(n))
      throw Error(fmt::format("cannot read checkpoint {}: the file ended early", quoted(path_)));
    sum_.update(data, n);
    left_ -= n;
  }
  template <class T>
  T value() {
    T v;
    bytes(&v, sizeof v);
    return v;
  }
  /// An array that must hold `expect` elements of sizeof(T) bytes (what `what` counts).
  template <class T>
  void array(std::vector<T>& v, const char* name, std::uint64_t expect, const char* what) {
    const auto count = value<std::uint64_t>();
    const auto elem = value<std::uint32_t>();
    if (count != expect || elem != sizeof(T))
      fail(fmt::format("inconsistent sizes: array '{}' holds {} elements of {} bytes, expected "
                       "{} ({}) of {} bytes",
                       name, count, elem, expect, what, sizeof(T)));
    if (count * sizeof(T) > left_)
      fail(fmt::format("inconsistent sizes: array '{}' runs past the payload", name));
    v.resize(count);
    if (count > 0) bytes(v.data(), count * sizeof(T));
  }
  [[nodiscard]] std::uint64_t left() const noexcept { return left_; }
  [[nodiscard]] std::uint64_t checksum() const noexcept { return sum_.digest(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(fmt::format("checkpoint {}: {}", quoted(path_), what));
  }

 private:
  std::ifstream& in_;
  const fs::path& path_;
  std::uint64_t left_;
  Checksum sum_;
};

// The checksum of the first `bytes` bytes of the file (the slow path of a failed parse).
std::uint64_t file_checksum(const fs::path& path, std::uint64_t bytes) {
  std::ifstream in(path, std::ios::binary);
  Checksum sum;
  std::vector<char> buf(1 << 20);
  while (bytes > 0 && in) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(bytes, buf.size()));
    in.read(buf.data(), static_cast<std::streamsize>(n));
    const auto got = static_cast<std::size_t>(in.gcount());
    sum.update(buf.data(), got);
    bytes -= got;
    if (got < n) break;
  }
  return sum.digest();
}

void read_payload(Reader& r, Checkpoint& c) {
  SimulationState& s = c.state;
  c.scenario_hash = r.value<std::uint64_t>();
  s.step = r.value<std::uint64_t>();
  s.box.lx = r.value<double>();
  s.box.ly = r.value<double>();
  s.box.height = r.value<double>();
  const auto n = r.value<std::uint64_t>();
  const auto p = r.value<std::uint64_t>();
  // The counts fix the payload's size: a corrupt count is refused before anything is
  // allocated for it.
  constexpr std::uint64_t kPerParticle = 7 * sizeof(Vec3d) + 7 * sizeof(double) +
                                         sizeof(std::uint64_t) + sizeof(std::uint32_t);
  constexpr std::uint64_t kPerPair = sizeof(Pair) + sizeof(Vec3d);
  constexpr std::uint64_t kFixed = 18 * kArrayHeaderBytes + 2 * sizeof(std::uint64_t);
  if (n > r.left() / kPerParticle || p > r.left() / kPerPair ||
      n * kPerParticle + p * kPerPair + kFixed != r.left())
    r.fail(fmt::format("inconsistent sizes: {} particles and {} pairs do not fill the payload "
                       "of {} bytes", n, p, r.left()));
  ParticleStore& q = s.particles;
  r.array(q.position, "position", n, "particles");
  r.array(q.velocity, "velocity", n, "particles");
  r.array(q.omega, "omega", n, "particles");
  r.array(q.force, "force", n, "particles");
  r.array(q.torque, "torque", n, "particles");
  r.array(q.radius, "radius", n, "particles");
  r.array(q.inv_mass, "inv_mass", n, "particles");
  r.array(q.inv_inertia, "inv_inertia", n, "particles");
  r.array(q.target_radius, "target_radius", n, "particles");
  r.array(q.mass, "mass", n, "particles");
  r.array(q.inertia, "inertia", n, "particles");
  r.array(q.id, "id", n, "particles");
  r.array(q.species, "species", n, "particles");
  NeighborState& nb = s.neighbors;
  r.array(nb.pairs, "pairs", p, "listed pairs");
  r.array(nb.history, "history", p, "listed pairs");
  r.array(nb.ref_position, "ref_position", n, "particles");
  r.array(nb.ref_radius, "ref_radius", n, "particles");
  r.array(s.wall_history, "wall_history", n, "particles");
  nb.builds = r.value<std::uint64_t>();
  nb.detector_pairs = r.value<std::uint64_t>();
  if (r.left() != 0)
    r.fail(fmt::format("inconsistent sizes: {} bytes of the payload are left over", r.left()));
  for (std::size_t k = 0; k < nb.pairs.size(); ++k) {
    const Pair& pr = nb.pairs[k];
    if (!(pr.i < pr.j && pr.j < n) || pr.reserved != 0)
      r.fail(fmt::format("inconsistent sizes: listed pair {} is ({}, {}) among {} particles", k,
                         pr.i, pr.j, n));
  }
}

}  // namespace

std::uint64_t checkpoint_checksum(const void* data, std::size_t bytes) noexcept {
  Checksum c;
  c.update(data, bytes);
  return c.digest();
}

void save_checkpoint(const fs::path& path, const SimulationState& s, std::uint64_t scenario_hash,
                     bool overwrite) {
  const ParticleStore& q = s.particles;
  const NeighborState& nb = s.neighbors;
  MGCD_ASSERT(nb.history.size() == nb.pairs.size(), "one tangential history per listed pair");
  MGCD_ASSERT(s.wall_history.size() == q.size(), "one wall history per particle");
  const std::uint64_t payload =
      8 + 8 + 3 * 8 + 8 + 8 + array_bytes(q.position) + array_bytes(q.velocity) +
      array_bytes(q.omega) + array_bytes(q.force) + array_bytes(q.torque) +
      array_bytes(q.radius) + array_bytes(q.inv_mass) + array_bytes(q.inv_inertia) +
      array_bytes(q.target_radius) + array_bytes(q.mass) + array_bytes(q.inertia) +
      array_bytes(q.id) + array_bytes(q.species) + array_bytes(nb.pairs) +
      array_bytes(nb.history) + array_bytes(nb.ref_position) + array_bytes(nb.ref_radius) +
      array_bytes(s.wall_history) + 8 + 8;
  AtomicFile out(path, overwrite);
  Writer w(out);
  w.bytes(kMagic.data(), kMagic.size());
  w.value(kCheckpointVersion);
  w.value(kByteOrder);
  w.value(payload);
  w.value(scenario_hash);
  w.value(s.step);
  w.value(s.box.lx);
  w.value(s.box.ly);
  w.value(s.box.height);
  w.value(std::uint64_t{q.size()});
  w.value(std::uint64_t{nb.pairs.size()});
  w.array(q.position);
  w.array(q.velocity);
  w.array(q.omega);
  w.array(q.force);
  w.array(q.torque);
  w.array(q.radius);
  w.array(q.inv_mass);
  w.array(q.inv_inertia);
  w.array(q.target_radius);
  w.array(q.mass);
  w.array(q.inertia);
  w.array(q.id);
  w.array(q.species);
  w.array(nb.pairs);
  w.array(nb.history);
  w.array(nb.ref_position);
  w.array(nb.ref_radius);
  w.array(s.wall_history);
  w.value(nb.builds);
  w.value(nb.detector_pairs);
  const std::uint64_t sum = w.checksum();
  out.write(&sum, sizeof sum);
  out.commit();
}

Checkpoint load_checkpoint(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status))
    throw Error(fmt::format("checkpoint {} does not exist", quoted(path)));
  if (fs::is_directory(status))
    throw Error(fmt::format("checkpoint {} is a directory", quoted(path)));
  const std::uint64_t size = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) throw Error(fmt::format("cannot open checkpoint {}", quoted(path)));

  std::array<unsigned char, kHeaderBytes> head{};
  in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  const auto got = static_cast<std::size_t>(in.gcount());
  if (std::memcmp(head.data(), kMagic.data(), std::min(got, kMagic.size())) != 0)
    throw Error(fmt::format("{} is not an mgcd checkpoint (bad magic)", quoted(path)));
  if (got < kHeaderBytes)
    throw Error(fmt::format("checkpoint {} is truncated: {} bytes, shorter than the {}-byte "
                            "header", quoted(path), size, kHeaderBytes));
  std::uint32_t version, order;
  std::uint64_t payload;
  std::memcpy(&version, head.data() + 8, 4);
  std::memcpy(&order, head.data() + 12, 4);
  std::memcpy(&payload, head.data() + 16, 8);
  if (order == kByteOrderSwapped)
    throw Error(fmt::format("checkpoint {} was written on a machine of the other byte order; "
                            "it cannot be read here", quoted(path)));
  if (order != kByteOrder)
    throw Error(fmt::format("checkpoint {} is corrupt: bad byte-order marker 0x{:08x}",
                            quoted(path), order));
  if (version != kCheckpointVersion)
    throw Error(fmt::format("checkpoint {} has format version {}; this build reads version {} "
                            "only (unsupported version)", quoted(path), version,
                            kCheckpointVersion));
  const std::uint64_t expect = kHeaderBytes + payload + kTrailerBytes;
  if (payload > size || size != expect)
    throw Error(fmt::format("checkpoint {} is {}: {} bytes, its header announces {}",
                            quoted(path), size < expect ? "truncated" : "inconsistent", size,
                            expect));

  Checkpoint c;
  Reader r(in, path, payload, head.data(), head.size());
  std::uint64_t sum = 0;
  try {
    read_payload(r, c);
    in.read(reinterpret_cast<char*>(&sum), sizeof sum);
    if (in.gcount() != sizeof sum)
      throw Error(fmt::format("cannot read checkpoint {}: the file ended early", quoted(path)));
  } catch (const Error&) {
    // A corrupt byte explains any parse error: say so when the checksum disagrees.
    std::uint64_t stored = 0;
    std::ifstream tail(path, std::ios::binary);
    tail.seekg(static_cast<std::streamoff>(size - kTrailerBytes));
    tail.read(reinterpret_cast<char*>(&stored), sizeof stored);
    if (file_checksum(path, size - kTrailerBytes) != stored)
      throw Error(fmt::format("checkpoint {} is corrupt (checksum mismatch)", quoted(path)));
    throw;
  }
  if (r.checksum() != sum)
    throw Error(fmt::format("checkpoint {} is corrupt (checksum mismatch)", quoted(path)));
  return c;
}

}  // namespace mgcd::io
