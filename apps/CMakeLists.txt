# The command-line programs. mgcd-detect, mgcd-boxes and mgcd-bench link mgcd::formats (and
# through it mgcd::core) only: no dem, Eigen or VTK; mgcd-pack links mgcd::io as well.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)

# Shared by the apps: the error convention and option helpers (apps/common/app_main.hpp).
add_library(mgcd_app_common INTERFACE)
target_include_directories(mgcd_app_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(mgcd_app_common INTERFACE
  mgcd::formats CLI11::CLI11 fmt::fmt mgcd_warnings mgcd_fp)
target_compile_definitions(mgcd_app_common INTERFACE MGCD_VERSION="${PROJECT_VERSION}")

add_subdirectory(mgcd-detect)
add_subdirectory(mgcd-boxes)
add_subdirectory(mgcd-bench)
add_subdirectory(mgcd-pack)
add_subdirectory(mgcd-sweep)

# The README's run command until the packing app exists: 200,000 power-law cubes with size
# ratio 100, then every overlapping pair, with statistics, into runs/example/.
set(MGCD_EXAMPLE_DIR ${CMAKE_SOURCE_DIR}/runs/example)
add_custom_target(run-example
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MGCD_EXAMPLE_DIR}
  COMMAND $<TARGET_FILE:mgcd-boxes> --workload powerlaw --n 200000 --ratio 100 --seed 1
          --out ${MGCD_EXAMPLE_DIR}/boxes.npy --domain-out ${MGCD_EXAMPLE_DIR}/domain.txt --force
  COMMAND $<TARGET_FILE:mgcd-detect> --boxes ${MGCD_EXAMPLE_DIR}/boxes.npy
          --pairs ${MGCD_EXAMPLE_DIR}/pairs.csv --stats ${MGCD_EXAMPLE_DIR}/stats.json
          --repeat 5 --force
  DEPENDS mgcd-boxes mgcd-detect
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  COMMENT "mgcd-detect on 200,000 power-law boxes (size ratio 100) -> runs/example/"
  USES_TERMINAL
  VERBATIM)
