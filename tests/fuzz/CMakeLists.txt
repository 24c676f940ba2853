# libFuzzer targets for every reader of a file a user hands mgcd (docs/reliability.md), built
# by the `fuzz` preset: clang, the libraries with -fsanitize=fuzzer-no-link,address,undefined
# (MGCD_FUZZ and MGCD_SANITIZE in the top-level CMakeLists.txt), each target linked with
# -fsanitize=fuzzer. Each target checks properties of what it parses, not only that nothing
# crashed: a failed property aborts, which libFuzzer reports and saves like a crash.
#
#   cmake --preset fuzz && cmake --build --preset fuzz
#   tests/fuzz/run_fuzzers.sh build/fuzz 60        # every target for 60 s from its seeds
#   ctest --preset fuzz                           # replays every seed and regression input once
set(MGCD_FUZZ_TARGETS scenario boxes_csv pairs_csv npy initial_csv lammps_data checkpoint pvd
  detect)
set(MGCD_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# The detector's files are mgcd::formats (core only); the DEM's run files are mgcd::io.
set(MGCD_FUZZ_FORMATS_TARGETS boxes_csv pairs_csv npy detect)
foreach(t IN LISTS MGCD_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  if(t IN_LIST MGCD_FUZZ_FORMATS_TARGETS)
    target_link_libraries(fuzz_${t} PRIVATE mgcd::formats mgcd_warnings)
  else()
    target_link_libraries(fuzz_${t} PRIVATE mgcd::io mgcd_warnings)
  endif()
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE MGCD_FUZZ_DATA_DIR="${MGCD_FUZZ_DIR}/data")
  # Replays the seeds and the regression inputs (each once, no mutation): a fixed bug stays
  # fixed. -runs=0 only loads the corpus, which runs every file in it.
  add_test(NAME fuzz.replay.${t}
    COMMAND fuzz_${t} -runs=0 -timeout=20 -rss_limit_mb=2048 -malloc_limit_mb=64
            ${MGCD_FUZZ_DIR}/corpus/${t})
  set_tests_properties(fuzz.replay.${t} PROPERTIES LABELS "fuzz" TIMEOUT 300)
endforeach()

# mgcd-detect's whole path: its domain rule (apps/mgcd-detect/detect_options.cpp) and every
# detector, compared with the brute-force oracle.
target_sources(fuzz_detect PRIVATE ${PROJECT_SOURCE_DIR}/apps/mgcd-detect/detect_options.cpp)
target_include_directories(fuzz_detect PRIVATE ${PROJECT_SOURCE_DIR}/apps/mgcd-detect
  ${PROJECT_SOURCE_DIR}/apps/common)
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(fuzz_detect PRIVATE CLI11::CLI11)
target_compile_definitions(fuzz_detect PRIVATE MGCD_VERSION="${PROJECT_VERSION}")
# The scenario target pre-reads [initial] with toml++ to keep its file names inside data/.
find_package(tomlplusplus CONFIG REQUIRED)
target_link_libraries(fuzz_scenario PRIVATE tomlplusplus::tomlplusplus)

add_custom_target(fuzzers)
foreach(t IN LISTS MGCD_FUZZ_TARGETS)
  add_dependencies(fuzzers fuzz_${t})
endforeach()
