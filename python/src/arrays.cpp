#include "arrays.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mgcd/core/parallel.hpp"
#include "mgcd/io/domain_text.hpp"
#include "mgcd/io/error.hpp"

namespace mgcd::python {

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += fmt::format("{}{}", k ? ", " : "", a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string expected_shape(py::ssize_t cols) {
  return cols == 0 ? "(N,)" : fmt::format("(N, {})", cols);
}

}  // namespace

DoubleRows double_rows(py::handle obj, std::string_view name, py::ssize_t cols) {
  const py::module_ np = py::module_::import("numpy");
  py::array a = py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj)
                                               : py::array(np.attr("asarray")(obj));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(fmt::format("{}: dtype {} is not a real number type (expected float64)",
                                      name, py::str(a.dtype()).cast<std::string>()));
  const bool shape_ok = cols == 0 ? a.ndim() == 1 : (a.ndim() == 2 && a.shape(1) == cols);
  if (!shape_ok)
    throw py::value_error(
        fmt::format("{}: shape {} (expected {})", name, shape_text(a), expected_shape(cols)));
  DoubleRows out;
  constexpr int kInPlace = py::array::c_style;
  if (py::isinstance<py::array_t<double, kInPlace>>(a) &&
      (a.flags() & py::detail::npy_api::NPY_ARRAY_ALIGNED_)) {
    out.keep = a;
  } else {
    out.keep = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!out.keep) throw py::error_already_set();
    out.converted = true;
  }
  out.data = static_cast<const double*>(out.keep.data());
  out.rows = static_cast<std::size_t>(out.keep.shape(0));
  return out;
}

void write_pairs(std::span<const Pair> pairs, std::int64_t* ij, std::int8_t* shifts) {
  par::parallel_for(0, pairs.size(), std::size_t{1} << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      ij[2 * k] = pairs[k].i;
      ij[2 * k + 1] = pairs[k].j;
    }
    if (shifts)
      for (std::size_t k = b; k < e; ++k)
        for (int a = 0; a < 3; ++a) shifts[3 * k + a] = pairs[k].shift[a];
  });
}

DomainArg domain_arg(py::handle domain, std::string_view periodic) {
  DomainArg out;
  if (!domain.is_none()) {
    py::array_t<double, py::array::c_style | py::array::forcecast> v;
    try {
      v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(domain);
    } catch (const py::error_already_set&) {
    }
    if (!v || v.size() != 6)
      throw py::value_error(
          "domain: expected six numbers (xmin, ymin, zmin, xmax, ymax, zmax) or (lo, hi)");
    const double* d = v.data();
    for (int k = 0; k < 3; ++k) {
      out.domain.lo[k] = d[k];
      out.domain.hi[k] = d[3 + k];
      if (!(std::isfinite(d[k]) && std::isfinite(d[3 + k]) && d[k] <= d[3 + k]))
        throw py::value_error(fmt::format(
            "domain: axis {} has bounds [{}, {}] (expected finite numbers with min <= max)",
            "xyz"[k], d[k], d[3 + k]));
    }
    out.given = true;
  }
  if (!periodic.empty()) {
    try {
      out.domain.periodic = io::parse_axes(periodic);
    } catch (const io::Error& e) {
      throw py::value_error(fmt::format("periodic: {}", e.what()));
    }
    if (!out.given)
      throw py::value_error("periodic: periodic axes need a domain (the periods are its extents)");
    for (int k = 0; k < 3; ++k)
      if (out.domain.periodic[k] && !(out.domain.hi[k] > out.domain.lo[k]))
        throw py::value_error(fmt::format("domain: periodic axis {} needs min < max", "xyz"[k]));
  }
  return out;
}

void throw_status(const Status& status) {
  switch (status.code) {
    case StatusCode::kInvalidBox:
    case StatusCode::kBoxTooLarge:
    case StatusCode::kShiftOverflow:
    case StatusCode::kInvalidDomain:
    case StatusCode::kInvalidOptions:
    case StatusCode::kTooManyBoxes:
      throw py::value_error(status.message);
    case StatusCode::kResourceLimit:
      PyErr_SetString(PyExc_MemoryError, status.message.c_str());
      throw py::error_already_set();
    case StatusCode::kOk:
      break;
  }
  throw std::runtime_error(status.message);
}

CallThreads::CallThreads(std::optional<int> threads) {
  if (threads) limit_.emplace(*threads);
}

std::optional<int> thread_arg(std::optional<int> threads) {
  if (threads && *threads < 1)
    throw py::value_error(
        fmt::format("threads: {} (expected None or a positive integer)", *threads));
  return threads;
}

}  // namespace mgcd::python
