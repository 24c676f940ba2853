#include "mgcd/io/files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "mgcd/io/csv.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/npy.hpp"

namespace mgcd::io {

FileFormat format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".csv") return FileFormat::kCsv;
  if (ext == ".npy") return FileFormat::kNpy;
  throw Error(fmt::format("'{}': unknown file type '{}' (the name must end in .csv or .npy)",
                          path.string(), ext));
}

std::vector<Aabb> read_boxes(const std::filesystem::path& path) {
  return format_of(path) == FileFormat::kCsv ? read_boxes_csv(path) : read_boxes_npy(path);
}

void write_boxes(const std::filesystem::path& path, std::span<const Aabb> boxes, bool overwrite) {
  if (format_of(path) == FileFormat::kCsv)
    write_boxes_csv(path, boxes, overwrite);
  else
    write_boxes_npy(path, boxes, overwrite);
}

PairList read_pairs(const std::filesystem::path& path) {
  return format_of(path) == FileFormat::kCsv ? read_pairs_csv(path) : read_pairs_npy(path);
}

void write_pairs(const std::filesystem::path& path, std::span<const Pair> pairs, bool overwrite) {
  if (format_of(path) == FileFormat::kCsv)
    write_pairs_csv(path, pairs, overwrite);
  else
    write_pairs_npy(path, pairs, overwrite);
}

}  // namespace mgcd::io
