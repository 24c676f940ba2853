#pragma once
/// Box and pair files chosen by extension: ".csv" (csv.hpp) or ".npy" (npy.hpp), any case.

#include <filesystem>
#include <span>
#include <vector>

#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"

namespace mgcd::io {

enum class FileFormat { kCsv, kNpy };

/// The format of `path` from its extension; throws Error naming the file otherwise.
[[nodiscard]] FileFormat format_of(const std::filesystem::path& path);

[[nodiscard]] std::vector<Aabb> read_boxes(const std::filesystem::path& path);
void write_boxes(const std::filesystem::path& path, std::span<const Aabb> boxes, bool overwrite);
[[nodiscard]] PairList read_pairs(const std::filesystem::path& path);
void write_pairs(const std::filesystem::path& path, std::span<const Pair> pairs, bool overwrite);

}  // namespace mgcd::io
