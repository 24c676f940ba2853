cmake_minimum_required(VERSION 3.25)
project(mgcd VERSION 0.1.0 DESCRIPTION "Multigrid contact detection and a threaded DEM packing simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MGCD_WERROR "Treat warnings as errors" OFF)
set(MGCD_SANITIZE "" CACHE STRING "Sanitizers: address,undefined | thread | empty")
option(MGCD_ASSERTS "Compile the cheap internal checks (MGCD_ASSERT) in: slots in range, pairs sorted, histories aligned" OFF)
option(MGCD_VALIDATE "Check every detector's whole output after each call (check_output in validate.hpp)" OFF)
set(MGCD_PARALLEL "tbb" CACHE STRING "Parallel backend of core/parallel.hpp: tbb | threads | serial")
set_property(CACHE MGCD_PARALLEL PROPERTY STRINGS tbb threads serial)
option(MGCD_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(MGCD_BUILD_APPS "Build the command-line programs" ON)
option(MGCD_CORE_ONLY "Build only mgcd::core (and its tests): no VTK/spdlog needed" OFF)
option(MGCD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the `fuzz` preset)" OFF)
# The MPI spatial decomposition (dist/, mgcd::dist): on by default when CMake finds MPI for C++
# (OpenMPI: `.ci/install-deps --mpi`); without it everything else builds and runs as one process.
set(mgcd_mpi_default OFF)
if(NOT MGCD_CORE_ONLY)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(mgcd_mpi_default ON)
  endif()
endif()
option(MGCD_MPI "Build the MPI spatial decomposition (dist/, needs MPI for C++)" ${mgcd_mpi_default})
if(MGCD_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "MGCD_MPI=ON, but MPI for C++ was not found (install it with: bash .ci/install-deps --mpi)")
elseif(NOT MGCD_MPI AND NOT MGCD_CORE_ONLY)
  message(STATUS "mgcd: the MPI decomposition (dist/) is skipped (MPI for C++ not found, or MGCD_MPI=OFF; "
    "`bash .ci/install-deps --mpi` installs OpenMPI)")
endif()

# Flags every mgcd target gets (not exported to consumers).
add_library(mgcd_warnings INTERFACE)
target_compile_options(mgcd_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${MGCD_WERROR}>:-Werror>
  # The detectors' candidate loops AND comparisons with `&` on purpose (no short-circuit branch
  # to mispredict: core/src/grid/overlap.hpp); clang (the fuzz preset) warns about every one.
  $<$<CXX_COMPILER_ID:Clang>:-Wno-bitwise-instead-of-logical>)
# Deterministic floating point: no fused multiply-add contraction, so results do not depend on
# how the compiler schedules a loop (Box2D does the same).
add_library(mgcd_fp INTERFACE)
target_compile_options(mgcd_fp INTERFACE -ffp-contract=off)
if(MGCD_SANITIZE)
  add_compile_options(-fsanitize=${MGCD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${MGCD_SANITIZE})
endif()
# clang (up to 18) leaves C++14's sized deallocation off unless asked; core's allocators use it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-fsized-deallocation)
endif()
if(MGCD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MGCD_FUZZ needs clang (libFuzzer): cmake --preset fuzz; "
                        ".ci/install-deps --fuzz installs it")
  endif()
  # Coverage feedback for libFuzzer in every library; the fuzz targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
install(TARGETS mgcd_warnings mgcd_fp EXPORT mgcdTargets)

# The `mgcd` Python module (python/): on by default when pybind11 is found for the interpreter
# MGCD_PYTHON_EXECUTABLE (Debian's /usr/bin/python3: `.ci/install-deps --python` installs it).
# A Python extension is a shared object, so the static libraries it links are then compiled as
# position-independent code; -fno-semantic-interposition keeps that from blocking inlining.
set(MGCD_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "Interpreter the mgcd Python module is built for")
set(mgcd_python_default OFF)
if(NOT MGCD_CORE_ONLY AND EXISTS "${MGCD_PYTHON_EXECUTABLE}")
  set(Python_EXECUTABLE "${MGCD_PYTHON_EXECUTABLE}")
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(mgcd_python_default ON)
  endif()
endif()
option(MGCD_BUILD_PYTHON "Build the mgcd Python module (python/, needs pybind11)" ${mgcd_python_default})
if(MGCD_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "MGCD_BUILD_PYTHON=ON, but pybind11 was not found for ${MGCD_PYTHON_EXECUTABLE} "
    "(install it with: bash .ci/install-deps --python)")
elseif(NOT MGCD_BUILD_PYTHON AND NOT MGCD_CORE_ONLY)
  message(STATUS "mgcd: the Python module is skipped (pybind11 for ${MGCD_PYTHON_EXECUTABLE} not "
    "found, or MGCD_BUILD_PYTHON=OFF; `bash .ci/install-deps --python` installs it)")
endif()
if(MGCD_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
if(MGCD_PARALLEL STREQUAL "tbb")
  find_package(TBB CONFIG REQUIRED)
endif()

add_subdirectory(core)
if(NOT MGCD_CORE_ONLY)
  add_subdirectory(dem)
  if(MGCD_MPI)
    add_subdirectory(dist)
  endif()
  add_subdirectory(io)
  if(MGCD_BUILD_APPS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
    add_subdirectory(apps)
  endif()
  if(MGCD_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()

if(MGCD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MGCD_FUZZ AND NOT MGCD_CORE_ONLY)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# Install + export so a downstream project can find_package(mgcd) and link mgcd::core.
include(CMakePackageConfigHelpers)
install(EXPORT mgcdTargets NAMESPACE mgcd:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mgcd)
configure_package_config_file(cmake/mgcdConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mgcdConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mgcd)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mgcdConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mgcdConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mgcdConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mgcd)
