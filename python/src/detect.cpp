#include "detect.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <array>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "mgcd/core/level_plan.hpp"
#include "mgcd/core/parallel.hpp"

namespace mgcd::python {

namespace {

constexpr Method kMethods[] = {Method::kMultigrid, Method::kMultigridSingleInsert,
                               Method::kSingleGrid, Method::kMultilevelBoxing, Method::kBruteForce};

/// The output arrays of one call, allocated with the GIL held and filled without it.
struct PairArrays {
  py::object ij, shifts;
  std::int64_t* ij_data = nullptr;
  std::int8_t* shift_data = nullptr;

  void allocate(std::size_t pairs, bool periodic) {
    py::gil_scoped_acquire gil;
    auto a = new_array<std::int64_t>(pairs, 2);
    ij_data = a.mutable_data();
    ij = std::move(a);
    if (periodic) {
      auto s = new_array<std::int8_t>(pairs, 3);
      shift_data = s.mutable_data();
      shifts = std::move(s);
    }
  }
  [[nodiscard]] py::object result() const {
    return shifts ? py::object(py::make_tuple(ij, shifts)) : ij;
  }
};

CellStorage storage_arg(std::string_view name) {
  if (name == "sorted") return CellStorage::kSorted;
  if (name == "hash") return CellStorage::kHash;
  throw py::value_error(
      fmt::format("storage: '{}' is unknown (expected 'sorted' or 'hash')", name));
}

py::dict stats_dict(const DetectStats& s) {
  py::dict seconds;
  seconds["validate"] = s.seconds.validate;
  seconds["bin"] = s.seconds.bin;
  seconds["scan"] = s.seconds.scan;
  seconds["merge"] = s.seconds.merge;
  seconds["total"] = s.seconds.total;
  py::list levels;
  for (const LevelStats& l : s.levels) {
    py::dict d;
    d["cell_size"] = l.cell_size;
    d["cell_edge"] = py::make_tuple(l.cell_edge[0], l.cell_edge[1], l.cell_edge[2]);
    d["native"] = l.native;
    d["target"] = l.target;
    d["native_cells"] = l.native_cells;
    d["target_cells"] = l.target_cells;
    d["entries"] = l.entries;
    d["pairs"] = l.pairs;
    levels.append(std::move(d));
  }
  py::dict out;
  out["method"] = s.method;
  out["n"] = s.n;
  out["pairs"] = s.pairs;
  out["candidates"] = s.candidates;
  out["peak_bytes"] = s.peak_bytes;
  out["seconds"] = std::move(seconds);
  out["levels"] = std::move(levels);
  return out;
}

}  // namespace

Method method_arg(std::string_view name) {
  Method m{};
  if (!parse_method(name, m))
    throw py::value_error(fmt::format(
        "method: '{}' is unknown (expected mgcd, mgcd-single-insert, nbs, boxing or brute)", name));
  return m;
}

PyDetector::PyDetector(Method method, const DetectorOptions& options)
    : detector_(make_detector(method, options)) {
  if (!detector_) throw py::value_error("method: no detector for this method");
}

py::object PyDetector::detect(py::handle boxes_obj, py::handle domain_obj,
                              std::string_view periodic, std::optional<int> threads) {
  const DoubleRows rows = double_rows(boxes_obj, "boxes", 6);
  DomainArg dom = domain_arg(domain_obj, periodic);
  (void)thread_arg(threads);
  const std::span<const Aabb> boxes(reinterpret_cast<const Aabb*>(rows.data), rows.rows);
  PairArrays out;
  Status status;
  {
    py::gil_scoped_release nogil;
    const std::lock_guard lock(mutex_);
    const CallThreads limit(threads);
    last_input_ = reinterpret_cast<std::uintptr_t>(rows.data);
    if (!dom.given) dom.domain = Domain::bounding(boxes);
    status = detector_->detect(boxes, dom.domain, pairs_);
    if (status.ok()) {
      out.allocate(pairs_.size(), dom.domain.any_periodic());
      write_pairs(pairs_, out.ij_data, out.shift_data);
    }
  }
  if (!status.ok()) throw_status(status);
  return out.result();
}

py::object PyDetector::detect_spheres(py::handle centers_obj, py::handle radii_obj,
                                      py::handle domain_obj, std::string_view periodic,
                                      std::optional<int> threads) {
  const DoubleRows centers = double_rows(centers_obj, "centers", 3);
  const DoubleRows radii = double_rows(radii_obj, "radii", 0);
  if (radii.rows != centers.rows)
    throw py::value_error(fmt::format("radii: {} values for {} centers", radii.rows, centers.rows));
  DomainArg dom = domain_arg(domain_obj, periodic);
  (void)thread_arg(threads);
  PairArrays out;
  Status status;
  std::size_t bad = 0;
  {
    py::gil_scoped_release nogil;
    const std::lock_guard lock(mutex_);
    const CallThreads limit(threads);
    last_input_ = reinterpret_cast<std::uintptr_t>(centers.data);
    bad = sphere_boxes(centers.data, radii.data, centers.rows, spheres_.boxes);
    if (bad == centers.rows) {
      if (!dom.given) dom.domain = Domain::bounding(spheres_.boxes);
      const TouchingSpheres touching(centers.data, radii.data, dom.domain);
      status = detector_->detect_filtered(spheres_.boxes, dom.domain, touching, pairs_);
    }
    if (bad == centers.rows && status.ok()) {
      out.allocate(pairs_.size(), dom.domain.any_periodic());
      write_pairs(pairs_, out.ij_data, out.shift_data);
    }
  }
  if (bad != centers.rows) {
    const double* c = centers.data + 3 * bad;
    throw py::value_error(fmt::format(
        "sphere {}: centre ({}, {}, {}), radius {} (expected finite numbers and a radius >= 0)",
        bad, c[0], c[1], c[2], radii.data[bad]));
  }
  if (!status.ok()) throw_status(status);
  return out.result();
}

py::dict PyDetector::stats() {
  DetectStats copy;
  {
    py::gil_scoped_release nogil;  // a running call holds the mutex and may want the GIL
    const std::lock_guard lock(mutex_);
    copy = detector_->stats();
  }
  return stats_dict(copy);
}

PyDetector& thread_detector(Method method) {
  thread_local std::array<std::unique_ptr<PyDetector>, std::size(kMethods)> detectors;
  std::size_t k = 0;
  while (kMethods[k] != method) ++k;
  if (!detectors[k]) detectors[k] = std::make_unique<PyDetector>(method, DetectorOptions{});
  return *detectors[k];
}

void bind_detect(py::module_& m) {
  py::class_<PyDetector>(m, "Detector", R"doc(
A reusable contact detector: keep one and call it repeatedly; its buffers are reused, so warm
calls allocate nothing but the returned arrays (as in C++).

Parameters
----------
method : str
    "mgcd-single-insert" (default: each object binned once at its own level), "mgcd" (the
    paper's MGCD), "nbs" (one grid), "boxing" (multilevel boxing) or "brute" (O(N^2) oracle).
    Every method returns the same pairs.
storage : str
    Cell storage: "sorted" (default) or "hash".
level_ratio : float, optional
    Geometric spacing of the level sizes (> 1) instead of the cost model's plan.
levels : sequence of float, optional
    Explicit level thresholds, strictly decreasing.
concurrent_levels : bool
    Run the levels of the multigrid as concurrent tasks.

Thread safety: calls on one Detector are serialised (it owns its buffers); the GIL is released
while it runs, so separate Detector objects in separate Python threads run at the same time.
)doc")
      .def(py::init([](std::string_view method, std::string_view storage,
                       std::optional<double> level_ratio, std::optional<std::vector<double>> levels,
                       bool concurrent_levels) {
             DetectorOptions o;
             o.storage = storage_arg(storage);
             if (level_ratio) {
               o.plan.cost_model = false;
               o.plan.ratio = *level_ratio;
             }
             if (levels) o.plan.thresholds = *levels;
             o.concurrent_levels = concurrent_levels;
             if (const std::string why = check_level_plan_options(o.plan); !why.empty())
               throw py::value_error(fmt::format("{}: {}", levels ? "levels" : "level_ratio", why));
             return std::make_unique<PyDetector>(method_arg(method), o);
           }),
           py::arg("method") = "mgcd-single-insert", py::kw_only(), py::arg("storage") = "sorted",
           py::arg("level_ratio") = py::none(), py::arg("levels") = py::none(),
           py::arg("concurrent_levels") = false)
      .def("detect", &PyDetector::detect, py::arg("boxes"), py::arg("domain") = py::none(),
           py::arg("periodic") = "", py::arg("threads") = py::none(),
           "As mgcd.detect, on this detector's reused buffers.")
      .def("detect_spheres", &PyDetector::detect_spheres, py::arg("centers"), py::arg("radii"),
           py::arg("domain") = py::none(), py::arg("periodic") = "",
           py::arg("threads") = py::none(),
           "As mgcd.detect_spheres, on this detector's reused buffers.")
      .def_property_readonly(
          "method", [](const PyDetector& d) { return std::string(d.method()); },
          "The method's name.")
      .def_property_readonly("stats", &PyDetector::stats,
                             "Statistics of the last call: n, pairs, candidates (box tests), "
                             "peak_bytes, seconds per phase, per-level sizes.")
      .def_property_readonly("last_input_address", &PyDetector::last_input_address,
                             "Address of the coordinates the last call read (0 before any): "
                             "equal to boxes.ctypes.data when the input was read in place.");

  m.def(
      "detect",
      [](py::handle boxes, py::handle domain, std::string_view periodic, std::string_view method,
         std::optional<int> threads) {
        return thread_detector(method_arg(method)).detect(boxes, domain, periodic, threads);
      },
      py::arg("boxes"), py::arg("domain") = py::none(), py::arg("periodic") = "",
      py::arg("method") = "mgcd-single-insert", py::arg("threads") = py::none(), R"doc(
Every pair of overlapping boxes (closed: touching boxes overlap).

Parameters
----------
boxes : (N, 6) array of float64
    Rows xmin, ymin, zmin, xmax, ymax, zmax. A C-contiguous float64 array is read in place
    (no copy); other real dtypes and layouts are converted once; anything else is a ValueError.
domain : six numbers or (lo, hi), optional
    xmin, ymin, zmin, xmax, ymax, zmax. Default: the boxes' bounding box, every axis open.
periodic : str
    Periodic axes, e.g. "xy" (needs domain; a box must be shorter than half the period).
method : str
    See mgcd.Detector. All methods return the same pairs.
threads : int, optional
    Threads for this call (default: all cores). The result does not depend on it.

Returns
-------
pairs : (P, 2) int64 array
    (i, j) with i < j, each overlapping pair once, sorted by i then j; a new array that owns
    its memory. With periodic axes, a tuple (pairs, shifts): shifts is (P, 3) int8, box j moved
    by shifts * period overlaps box i.

Raises ValueError for bad boxes (NaN, infinity, lo > hi; the message names the index) and bad
arguments. The GIL is released while the detector runs; each Python thread keeps its own warm
detector per method.
)doc");

  m.def(
      "detect_spheres",
      [](py::handle centers, py::handle radii, py::handle domain, std::string_view periodic,
         std::string_view method, std::optional<int> threads) {
        return thread_detector(method_arg(method))
            .detect_spheres(centers, radii, domain, periodic, threads);
      },
      py::arg("centers"), py::arg("radii"), py::arg("domain") = py::none(),
      py::arg("periodic") = "", py::arg("method") = "mgcd-single-insert",
      py::arg("threads") = py::none(), R"doc(
Every pair of touching spheres: |x_i - x_j| <= r_i + r_j (the minimum image on periodic axes).

The broad phase runs on the spheres' bounding cubes, then each candidate pair gets the exact
sphere-sphere test. Arguments and result as mgcd.detect, with centers an (N, 3) and radii an
(N,) float64 array (read in place when C-contiguous float64). A non-finite centre or a radius
that is negative or not finite is a ValueError naming the sphere.
)doc");
}

}  // namespace mgcd::python
