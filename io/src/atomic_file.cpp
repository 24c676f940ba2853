#include "mgcd/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "mgcd/io/error.hpp"

namespace mgcd::io {
namespace fs = std::filesystem;

namespace {
std::string quoted(const fs::path& p) { return fmt::format("'{}'", p.string()); }

// A fresh, exclusively created file name beside `path`. The name starts with a dot so that
// globs over the destination folder do not pick it up while it is being written.
fs::path make_temp(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path temp = dir / fmt::format(".{}.tmp.{}.{}", path.filename().string(), ::getpid(),
                                            counter.fetch_add(1));
    // 0666 and the umask: the final file gets the permissions a plain create would give it.
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return temp;
    }
    if (errno != EEXIST)
      throw Error(fmt::format("cannot create {}: {}", quoted(path), std::strerror(errno)));
  }
  throw Error(fmt::format("cannot create a temporary file beside {}", quoted(path)));
}
}  // namespace

namespace {
// The writer's process id of a temporary file name ".NAME.tmp.PID.N" (make_temp), or 0.
pid_t temp_owner(std::string_view name) {
  if (name.size() < 2 || name.front() != '.') return 0;
  const std::size_t dot = name.rfind('.');  // before N
  if (dot == std::string_view::npos || dot < 6) return 0;
  const std::size_t tmp = name.rfind(".tmp.", dot - 1);  // ".tmp." before PID
  if (tmp == std::string_view::npos || tmp == 0 || tmp + 5 >= dot) return 0;
  const std::string_view pid = name.substr(tmp + 5, dot - tmp - 5);
  const std::string_view n = name.substr(dot + 1);
  long v = 0;
  unsigned long k = 0;
  const auto a = std::from_chars(pid.data(), pid.data() + pid.size(), v);
  const auto b = std::from_chars(n.data(), n.data() + n.size(), k);
  if (n.empty() || a.ec != std::errc{} || a.ptr != pid.data() + pid.size() || b.ec != std::errc{} ||
      b.ptr != n.data() + n.size() || v <= 0)
    return 0;
  return static_cast<pid_t>(v);
}
}  // namespace

std::size_t remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t owner = temp_owner(it->path().filename().string());
    if (owner > 0 && owner != ::getpid() && ::kill(owner, 0) != 0 && errno == ESRCH &&
        it->is_regular_file(ec))
      stale.push_back(it->path());
  }
  std::size_t removed = 0;
  for (const fs::path& p : stale) removed += fs::remove(p, ec) ? 1 : 0;
  return removed;
}

void check_writable(const fs::path& path, bool overwrite) {
  std::error_code ec;
  if (!overwrite && fs::exists(fs::symlink_status(path, ec)))
    throw Error(quoted(path) + " already exists; refusing to overwrite it");
  if (fs::is_directory(path, ec)) throw Error(quoted(path) + " is a directory");
}

AtomicFile::AtomicFile(fs::path path, bool overwrite)
    : path_(std::move(path)), overwrite_(overwrite) {
  if (path_.empty()) throw Error("empty output file name");
  check_writable(path_, overwrite_);
  temp_ = make_temp(path_);
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    discard();
    throw Error(fmt::format("cannot open {} for writing", quoted(path_)));
  }
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::write(const void* data, std::size_t bytes) {
  out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
}

void AtomicFile::finish() {
  if (done_)
    throw Error(fmt::format("write to {} was already committed or discarded", quoted(path_)));
  if (finished_) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    discard();
    throw Error(fmt::format("write to {} failed (disk full or I/O error)", quoted(path_)));
  }
  finished_ = true;
}

void AtomicFile::commit() {
  finish();
  try {
    check_writable(path_, overwrite_);
  } catch (...) {
    discard();
    throw;
  }
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) {
    discard();
    throw Error(fmt::format("cannot move the finished file into place at {}: {}", quoted(path_),
                            ec.message()));
  }
  done_ = true;
}

void AtomicFile::discard() noexcept {
  if (done_) return;
  done_ = true;
  if (out_.is_open()) out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

}  // namespace mgcd::io
