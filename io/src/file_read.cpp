#include "file_read.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "mgcd/io/error.hpp"

namespace mgcd::io::detail {
namespace fs = std::filesystem;

std::string quoted(const fs::path& p) { return fmt::format("'{}'", p.string()); }

std::ifstream open_for_reading(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw Error(fmt::format("cannot read {}: is a directory", quoted(path)));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw Error(fmt::format("cannot open {}: {}", quoted(path),
                            err != 0 ? std::strerror(err) : "unknown error"));
  }
  return in;
}

std::string read_all(const fs::path& path) {
  std::ifstream in = open_for_reading(path);
  std::string data;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {
    data.resize(static_cast<std::size_t>(size));
    read_exact(in, data.data(), data.size(), path, "contents");
  }
  return data;
}

void read_exact(std::ifstream& in, void* dst, std::size_t bytes, const fs::path& path,
                const char* what) {
  in.read(static_cast<char*>(dst), static_cast<std::streamsize>(bytes));
  if (static_cast<std::size_t>(in.gcount()) != bytes)
    throw Error(fmt::format("{}: file is truncated (reading the {}: expected {} bytes, got {})",
                            quoted(path), what, bytes, in.gcount()));
}

}  // namespace mgcd::io::detail
