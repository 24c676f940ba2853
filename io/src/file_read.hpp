#pragma once
// Internal: reading whole files with errors that name the file.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>

namespace mgcd::io::detail {

/// "'path'" for messages.
[[nodiscard]] std::string quoted(const std::filesystem::path& p);

/// Opens `path` for binary reading; throws Error naming the file and the reason.
[[nodiscard]] std::ifstream open_for_reading(const std::filesystem::path& path);

/// The whole file as bytes.
[[nodiscard]] std::string read_all(const std::filesystem::path& path);

/// Reads exactly `bytes` bytes or throws Error ("truncated", naming the file and `what`).
void read_exact(std::ifstream& in, void* dst, std::size_t bytes, const std::filesystem::path& path,
                const char* what);

}  // namespace mgcd::io::detail
