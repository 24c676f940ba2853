#pragma once
// NumPy arrays in and out of the bindings.
//
// In: a float64 C-contiguous aligned array is read in place (its data pointer is what the
// detector sees); any other real numeric array, or a nested sequence, is converted once to such
// an array; complex, boolean, object and string data and wrong shapes are refused with a
// ValueError that names the argument.
// Out: arrays are allocated by NumPy first (they own their memory) and written once.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "mgcd/core/domain.hpp"
#include "mgcd/core/pair.hpp"
#include "mgcd/core/parallel.hpp"
#include "mgcd/core/status.hpp"

namespace mgcd::python {

namespace py = pybind11;

/// Rows of `cols` float64 values (cols == 0: a 1-D array of `rows` values).
struct DoubleRows {
  const double* data = nullptr;
  std::size_t rows = 0;
  py::array keep;          ///< The array `data` points into: the caller's, or the converted copy.
  bool converted = false;  ///< True when the input was copied into a new float64 array.
};

/// Reads `obj` as an (n, cols) float64 C-contiguous array (or (n,) when cols == 0), in place when
/// it already is one. Throws ValueError naming `name` for wrong shapes and non-real dtypes.
[[nodiscard]] DoubleRows double_rows(py::handle obj, std::string_view name, py::ssize_t cols);

/// An owned (rows, cols) array of T, C order, allocated by NumPy (cols == 0: 1-D).
template <class T>
[[nodiscard]] py::array_t<T> new_array(std::size_t rows, std::size_t cols) {
  if (cols == 0) return py::array_t<T>(static_cast<py::ssize_t>(rows));
  return py::array_t<T>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
}

/// Writes pairs as (i, j) int64 rows and, when `shifts` is not null, their shifts as int8 rows
/// of 3. Runs in parallel; call it without the GIL (it touches no Python object).
void write_pairs(std::span<const Pair> pairs, std::int64_t* ij, std::int8_t* shifts);

/// The domain argument: None (the inputs' bounding box, open), six numbers (xmin, ymin, zmin,
/// xmax, ymax, zmax) or a pair of triples (lo, hi); `periodic` names periodic axes ("xy").
/// Throws ValueError on malformed values, on periodic axes without a domain or with hi <= lo.
struct DomainArg {
  Domain domain;
  bool given = false;  ///< False: use Domain::bounding() of the inputs.
};
[[nodiscard]] DomainArg domain_arg(py::handle domain, std::string_view periodic);

/// Throws the Python exception for a failed Status: ValueError for bad input (the message
/// names the box), MemoryError for kResourceLimit, RuntimeError otherwise.
[[noreturn]] void throw_status(const Status& status);

/// A thread count argument: None (all cores) or >= 1 (ValueError otherwise).
[[nodiscard]] std::optional<int> thread_arg(std::optional<int> threads);

/// The thread cap of a call or a stretch of steps (none: all cores); process-wide while it
/// lives, as mgcd::par::ThreadLimit is. Construct it without the GIL.
class CallThreads {
 public:
  explicit CallThreads(std::optional<int> threads);

 private:
  std::optional<par::ThreadLimit> limit_;
};

}  // namespace mgcd::python
