# dem tests: closed-form physics of one contact, periodic images, energy, measures, the
# neighbour list, determinism and run control (label "dem"); the 10^4-sphere growing check is
# its own executable with the extra label "slow".
add_executable(mgcd_dem_tests
  test_collisions.cpp
  test_cut_choice.cpp
  test_fixed_point.cpp
  test_force_pieces.cpp
  test_halo.cpp
  test_measures.cpp
  test_morton.cpp
  test_morton_split.cpp
  test_neighbors_determinism.cpp
  test_owned_tally.cpp
  test_periodic_and_energy.cpp
  test_rebuild_criterion.cpp
  test_run_control.cpp
)
target_link_libraries(mgcd_dem_tests PRIVATE mgcd::dem mgcd_warnings GTest::gtest_main)
# test_cut_choice.cpp, test_fixed_point.cpp, test_halo.cpp, test_morton_split.cpp and
# test_owned_tally.cpp test internals of dem/src.
target_include_directories(mgcd_dem_tests PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
gtest_discover_tests(mgcd_dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dem")

add_executable(mgcd_dem_slow_tests test_growing_slow.cpp)
target_link_libraries(mgcd_dem_slow_tests PRIVATE mgcd::dem mgcd_warnings GTest::gtest_main)
gtest_discover_tests(mgcd_dem_slow_tests DISCOVERY_TIMEOUT 60 TEST_LIST mgcd_dem_slow_list
  PROPERTIES TIMEOUT 600)
# Two labels ("dem" and "slow") do not survive gtest_discover_tests' PROPERTIES (the list is
# split into separate arguments), so they are set by a file ctest includes after discovery.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake
  "foreach(t IN LISTS mgcd_dem_slow_list)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"dem;slow\")\nendforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake)

# Development benchmark (not a test): particle-steps/s per window and thread count.
add_executable(mgcd_dem_throughput dem_throughput.cpp)
target_link_libraries(mgcd_dem_throughput PRIVATE mgcd::dem mgcd_warnings)
