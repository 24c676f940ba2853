#pragma once
// mgcd.Detector: a reusable contact detector over NumPy arrays (boxes or spheres).
//
// Threading: the GIL is released while the detector runs; a mutex serialises the calls of one
// Detector object (it owns reusable buffers), so two Python threads may share one safely and two
// Detector objects run at the same time. The module-level mgcd.detect() keeps one detector per
// Python thread and method, so that repeated calls are warm too.

#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>

#include "mgcd/core/detector.hpp"
#include "spheres.hpp"

namespace mgcd::python {

namespace py = pybind11;

class PyDetector {
 public:
  PyDetector(Method method, const DetectorOptions& options);

  /// Pairs of overlapping boxes: (P, 2) int64, plus (P, 3) int8 shifts when periodic.
  [[nodiscard]] py::object detect(py::handle boxes, py::handle domain, std::string_view periodic,
                                  std::optional<int> threads);
  /// Pairs of touching spheres (broad phase on their boxes, then the exact test).
  [[nodiscard]] py::object detect_spheres(py::handle centers, py::handle radii, py::handle domain,
                                          std::string_view periodic, std::optional<int> threads);

  [[nodiscard]] std::string_view method() const noexcept { return detector_->name(); }
  /// The last call's statistics (as a dict: pairs, candidates, seconds per phase, levels).
  [[nodiscard]] py::dict stats();
  /// The address of the box data the last call read (for zero-copy checks), 0 before a call.
  [[nodiscard]] std::uintptr_t last_input_address() const noexcept { return last_input_; }

 private:
  std::mutex mutex_;
  std::unique_ptr<Detector> detector_;
  PairList pairs_;
  SphereScratch spheres_;
  std::uintptr_t last_input_ = 0;
};

/// The calling thread's detector for `method` with default options (created on first use).
[[nodiscard]] PyDetector& thread_detector(Method method);

/// Parses a method name as the CLI spells it; ValueError listing the names otherwise.
[[nodiscard]] Method method_arg(std::string_view name);

void bind_detect(py::module_& m);

}  // namespace mgcd::python
