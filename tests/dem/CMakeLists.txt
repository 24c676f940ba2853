# dem tests: closed-form physics of one contact, periodic images, energy, measures, the
# neighbour list, determinism and run control (label "dem"); the 10^4-sphere growing check is
# its own executable with the extra label "slow".
add_executable(mgcd_dem_tests
  test_collisions.cpp
  test_measures.cpp
  test_neighbors_determinism.cpp
  test_periodic_and_energy.cpp
  test_run_control.cpp
)
target_link_libraries(mgcd_dem_tests PRIVATE mgcd::dem mgcd_warnings GTest::gtest_main)
gtest_discover_tests(mgcd_dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dem")

add_executable(mgcd_dem_slow_tests test_growing_slow.cpp)
target_link_libraries(mgcd_dem_slow_tests PRIVATE mgcd::dem mgcd_warnings GTest::gtest_main)
gtest_discover_tests(mgcd_dem_slow_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dem;slow" TIMEOUT 600)

# Development benchmark (not a test): particle-steps/s per window and thread count.
add_executable(mgcd_dem_throughput dem_throughput.cpp)
target_link_libraries(mgcd_dem_throughput PRIVATE mgcd::dem mgcd_warnings)
