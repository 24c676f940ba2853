#pragma once
/// Boxes and pairs as NumPy .npy files (format versions 1.0, 2.0 and 3.0 read, 1.0 written).
///
/// A .npy file is the magic "\x93NUMPY", a version, a header length, a Python dict literal with
/// 'descr', 'fortran_order' and 'shape', padded so the data starts at a multiple of 64 bytes,
/// then the raw array. Boxes are float64 '<f8' of shape (N, 6) in C order, columns
/// xmin,ymin,zmin,xmax,ymax,zmax (what `np.save(f, a)` writes for such an array). Pairs are int64
/// '<i8' of shape (P, 2), rows sorted by i then j with i < j. Anything else is rejected with an
/// Error saying what was found (dtype, shape, fortran_order). Writers are atomic.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mgcd/core/geometry.hpp"
#include "mgcd/core/pair.hpp"

namespace mgcd::io {

struct NpyHeader {
  int major = 1;
  int minor = 0;
  std::string descr;  ///< e.g. "<f8"; structured dtypes are rejected.
  bool fortran_order = false;
  std::vector<std::uint64_t> shape;
  std::size_t data_offset = 0;  ///< Bytes from the start of the file to the array.
};

/// Parses the header at the start of `bytes` (which must hold at least the whole header).
/// Throws Error naming `source` when it is not a well-formed .npy header.
[[nodiscard]] NpyHeader parse_npy_header(std::string_view bytes, std::string_view source);
/// A version 1.0 header (preamble, dict, padding and newline) for a C-order array.
[[nodiscard]] std::string format_npy_header(std::string_view descr,
                                            std::span<const std::uint64_t> shape);
/// A shape as Python prints it: "(10, 6)", "(10,)", "()".
[[nodiscard]] std::string shape_string(std::span<const std::uint64_t> shape);
/// Reads the header of a file (and nothing more).
[[nodiscard]] NpyHeader read_npy_header(const std::filesystem::path& path);

/// Read the header, check it against the file's size (before anything is allocated for the
/// rows), then stream the rows in.
[[nodiscard]] std::vector<Aabb> read_boxes_npy(const std::filesystem::path& path);
/// The same over a whole file's bytes in memory; `source` names it in messages.
[[nodiscard]] std::vector<Aabb> parse_boxes_npy(std::string_view bytes, std::string_view source);
void write_boxes_npy(const std::filesystem::path& path, std::span<const Aabb> boxes,
                     bool overwrite);

/// Pairs read back have a zero shift. Indices must be in [0, 2^32 - 1).
[[nodiscard]] PairList read_pairs_npy(const std::filesystem::path& path);
[[nodiscard]] PairList parse_pairs_npy(std::string_view bytes, std::string_view source);
/// Writes (i, j) as int64, sorted by i then j (sorting a copy when needed). Throws Error,
/// writing nothing, when some pair has i >= j.
void write_pairs_npy(const std::filesystem::path& path, std::span<const Pair> pairs,
                     bool overwrite);

}  // namespace mgcd::io
