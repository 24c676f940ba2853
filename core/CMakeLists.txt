# mgcd::core — contact detection: geometry, domains, grid levels, cells, detectors, pair lists.
# Knows no particles and no files.
add_library(mgcd_core
  src/assert.cpp
  src/brute_force.cpp
  src/detector.cpp
  src/level_plan.cpp
  src/multigrid.cpp
  src/multilevel_boxing.cpp
  src/parallel.cpp
  src/team.cpp
  src/single_grid.cpp
  src/validate.cpp
  src/workloads.cpp
  src/grid/cell_grid.cpp
  src/grid/cell_hash.cpp
  src/grid/cost_model.cpp
  src/grid/grid_geometry.cpp
  src/grid/huge_alloc.cpp
  src/grid/level_scans.cpp
  src/grid/levels.cpp
  src/grid/pair_sink.cpp
)
add_library(mgcd::core ALIAS mgcd_core)
set_target_properties(mgcd_core PROPERTIES EXPORT_NAME core OUTPUT_NAME mgcd_core)
target_include_directories(mgcd_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(mgcd_core PUBLIC cxx_std_20)
find_package(fmt CONFIG REQUIRED)
target_link_libraries(mgcd_core PRIVATE mgcd_warnings mgcd_fp fmt::fmt PUBLIC Threads::Threads)
if(MGCD_FUZZ)
  # The detectors parse nothing: their comparisons are loop bounds and sort keys, whose
  # libFuzzer comparison hooks (trace-cmp) took 45 % of fuzz_detect's time and steer no
  # mutation (its inputs are a structured decoding in which every byte is valid). Edge coverage
  # stays; the readers (mgcd::formats, mgcd::io) keep trace-cmp for their keywords and magic.
  target_compile_options(mgcd_core PRIVATE -fno-sanitize-coverage=trace-cmp)
endif()
if(MGCD_PARALLEL STREQUAL "tbb")
  target_link_libraries(mgcd_core PUBLIC TBB::tbb)
  target_compile_definitions(mgcd_core PUBLIC MGCD_PARALLEL_TBB=1 MGCD_PARALLEL_THREADS=0)
elseif(MGCD_PARALLEL STREQUAL "threads")
  target_compile_definitions(mgcd_core PUBLIC MGCD_PARALLEL_TBB=0 MGCD_PARALLEL_THREADS=1)
elseif(MGCD_PARALLEL STREQUAL "serial")
  target_compile_definitions(mgcd_core PUBLIC MGCD_PARALLEL_TBB=0 MGCD_PARALLEL_THREADS=0)
else()
  message(FATAL_ERROR "MGCD_PARALLEL must be tbb, threads or serial (got '${MGCD_PARALLEL}')")
endif()
# The two levels of internal checks (core/include/mgcd/core/assert.hpp), for every library
# above core too.
if(MGCD_ASSERTS)
  target_compile_definitions(mgcd_core PUBLIC MGCD_ASSERTS=1)
endif()
if(MGCD_VALIDATE)
  target_compile_definitions(mgcd_core PUBLIC MGCD_VALIDATE=1)
endif()

install(TARGETS mgcd_core EXPORT mgcdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mgcd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
