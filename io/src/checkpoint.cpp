#include "mgcd/io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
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

// Where a checkpoint's bytes come from: a file being read, or the whole file in memory.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Reads exactly n bytes; false when the source ends first.
  virtual bool read(void* data, std::size_t n) = 0;
};

class FileSource final : public ByteSource {
 public:
  explicit FileSource(std::ifstream& in) : in_(in) {}
  bool read(void* data, std::size_t n) override {
    in_.read(static_cast<char*>(data), static_cast<std::streamsize>(n));
    return in_.gcount() == static_cast<std::streamsize>(n);
  }

 private:
  std::ifstream& in_;
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(std::string_view bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}
  bool read(void* data, std::size_t n) override {
    if (n > bytes_.size() - pos_) return false;
    if (n > 0) std::memcpy(data, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }

 private:
  std::string_view bytes_;
  std::size_t pos_;
};

class Reader {
 public:
  /// Reads `payload` bytes from `in`; the checksum starts with the `head` bytes already read.
  Reader(ByteSource& in, std::string_view source, std::uint64_t payload, const unsigned char* head,
         std::size_t head_bytes)
      : in_(in), source_(source), left_(payload) {
    sum_.update(head, head_bytes);
  }
  void bytes(void* data, std::size_t n) {
    if (n > left_) fail("inconsistent sizes: the arrays run past the payload");
    if (!in_.read(data, n))
      throw Error(fmt::format("cannot read checkpoint '{}': the file ended early", source_));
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
    throw Error(fmt::format("checkpoint '{}': {}", source_, what));
  }

 private:
  ByteSource& in_;
  std::string_view source_;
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

// The values a run can continue from: every number finite, sizes and masses positive. A run
// never saves a state that failed these (it stops with an error first), so a file that fails
// them was not written by mgcd-pack as it is: refuse it rather than resume into NaNs.
void check_values(const Checkpoint& c, std::string_view source) {
  const SimulationState& s = c.state;
  auto fail = [&](const std::string& what) {
    throw Error(fmt::format("checkpoint '{}': invalid value: {}", source, what));
  };
  for (const auto& [name, v] :
       {std::pair{"lx", s.box.lx}, {"ly", s.box.ly}, {"height", s.box.height}})
    if (!(std::isfinite(v) && v > 0.0))
      fail(fmt::format("box {} = {} (must be finite and > 0)", name, v));
  auto finite3 = [](const Vec3d& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
  };
  auto vectors = [&](const std::vector<Vec3d>& a, const char* name) {
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!finite3(a[k])) fail(fmt::format("{}[{}] is not finite", name, k));
  };
  auto scalars = [&](const std::vector<double>& a, const char* name, bool zero_ok) {
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!(std::isfinite(a[k]) && (zero_ok ? a[k] >= 0.0 : a[k] > 0.0)))
        fail(fmt::format("{}[{}] = {} (must be finite and {} 0)", name, k, a[k],
                         zero_ok ? ">=" : ">"));
  };
  const ParticleStore& q = s.particles;
  vectors(q.position, "position");
  vectors(q.velocity, "velocity");
  vectors(q.omega, "omega");
  vectors(q.force, "force");
  vectors(q.torque, "torque");
  scalars(q.radius, "radius", true);
  scalars(q.target_radius, "target_radius", false);
  scalars(q.mass, "mass", false);
  scalars(q.inertia, "inertia", false);
  scalars(q.inv_mass, "inv_mass", false);
  scalars(q.inv_inertia, "inv_inertia", false);
  vectors(s.neighbors.history, "history");
  vectors(s.neighbors.ref_position, "ref_position");
  scalars(s.neighbors.ref_radius, "ref_radius", true);
  vectors(s.wall_history, "wall_history");
}

namespace {

// Checks the fixed header (`got` of its bytes were read from a file of `size` bytes); returns
// the payload's size.
std::uint64_t check_header(const unsigned char* head, std::size_t got, std::uint64_t size,
                           std::string_view source) {
  if (std::memcmp(head, kMagic.data(), std::min(got, kMagic.size())) != 0)
    throw Error(fmt::format("'{}' is not an mgcd checkpoint (bad magic)", source));
  if (got < kHeaderBytes)
    throw Error(
        fmt::format("checkpoint '{}' is truncated: {} bytes, shorter than the {}-byte "
                    "header",
                    source, size, kHeaderBytes));
  std::uint32_t version, order;
  std::uint64_t payload;
  std::memcpy(&version, head + 8, 4);
  std::memcpy(&order, head + 12, 4);
  std::memcpy(&payload, head + 16, 8);
  if (order == kByteOrderSwapped)
    throw Error(
        fmt::format("checkpoint '{}' was written on a machine of the other byte order; "
                    "it cannot be read here",
                    source));
  if (order != kByteOrder)
    throw Error(
        fmt::format("checkpoint '{}' is corrupt: bad byte-order marker 0x{:08x}", source, order));
  if (version != kCheckpointVersion)
    throw Error(
        fmt::format("checkpoint '{}' has format version {}; this build reads version {} "
                    "only (unsupported version)",
                    source, version, kCheckpointVersion));
  // The announced size, saturated (a corrupt payload size must not wrap around).
  const std::uint64_t expect = payload > size ? std::numeric_limits<std::uint64_t>::max()
                                              : kHeaderBytes + payload + kTrailerBytes;
  if (size != expect)
    throw Error(fmt::format("checkpoint '{}' is {}: {} bytes, its header announces {}", source,
                            size < expect ? "truncated" : "inconsistent", size,
                            payload > size ? fmt::format("a payload of {} bytes", payload)
                                           : fmt::format("{}", expect)));
  return payload;
}

// Reads the payload and the trailer after the header. `stored_sum_matches()` tells, after a
// parse error, whether the file's stored checksum matches its bytes: when it does not, a corrupt
// byte explains the error and the message says so.
template <class StoredSumMatches>
Checkpoint read_checkpoint(ByteSource& in, std::string_view source, std::uint64_t payload,
                           const unsigned char* head, StoredSumMatches&& stored_sum_matches) {
  Checkpoint c;
  Reader r(in, source, payload, head, kHeaderBytes);
  std::uint64_t sum = 0;
  try {
    read_payload(r, c);
    if (!in.read(&sum, sizeof sum))
      throw Error(fmt::format("cannot read checkpoint '{}': the file ended early", source));
  } catch (const Error&) {
    if (!stored_sum_matches())
      throw Error(fmt::format("checkpoint '{}' is corrupt (checksum mismatch)", source));
    throw;
  }
  if (r.checksum() != sum)
    throw Error(fmt::format("checkpoint '{}' is corrupt (checksum mismatch)", source));
  check_values(c, source);
  return c;
}

}  // namespace

Checkpoint load_checkpoint(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) throw Error(fmt::format("checkpoint {} does not exist", quoted(path)));
  if (fs::is_directory(status))
    throw Error(fmt::format("checkpoint {} is a directory", quoted(path)));
  const std::uint64_t size = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) throw Error(fmt::format("cannot open checkpoint {}", quoted(path)));
  const std::string source = path.string();
  std::array<unsigned char, kHeaderBytes> head{};
  in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  const std::uint64_t payload =
      check_header(head.data(), static_cast<std::size_t>(in.gcount()), size, source);
  FileSource file(in);
  return read_checkpoint(file, source, payload, head.data(), [&] {
    std::uint64_t stored = 0;
    std::ifstream tail(path, std::ios::binary);
    tail.seekg(static_cast<std::streamoff>(size - kTrailerBytes));
    tail.read(reinterpret_cast<char*>(&stored), sizeof stored);
    return file_checksum(path, size - kTrailerBytes) == stored;
  });
}

Checkpoint parse_checkpoint(std::string_view bytes, std::string_view source) {
  std::array<unsigned char, kHeaderBytes> head{};
  const std::size_t got = std::min(bytes.size(), kHeaderBytes);
  if (got > 0) std::memcpy(head.data(), bytes.data(), got);
  const std::uint64_t payload = check_header(head.data(), got, bytes.size(), source);
  MemorySource memory(bytes, kHeaderBytes);
  return read_checkpoint(memory, source, payload, head.data(), [&] {
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + bytes.size() - kTrailerBytes, sizeof stored);
    return checkpoint_checksum(bytes.data(), bytes.size() - kTrailerBytes) == stored;
  });
}

}  // namespace mgcd::io
