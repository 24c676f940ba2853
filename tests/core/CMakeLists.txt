add_executable(mgcd_core_tests
  test_parallel.cpp
  test_radix_sort.cpp
  test_pair_sink.cpp
  test_pair_filter.cpp
  test_detectors.cpp
  test_huge_alloc.cpp
  test_internal_checks.cpp
  test_level_plan.cpp
  test_validate.cpp
)
target_link_libraries(mgcd_core_tests PRIVATE mgcd::core mgcd_warnings GTest::gtest_main)
# Internal headers of core, for the tests of its internals (test_huge_alloc.cpp, and the size
# histogram in test_level_plan.cpp).
target_include_directories(mgcd_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
gtest_discover_tests(mgcd_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "core")

# Replaces global operator new to count allocations: its own executable, and not in sanitizer
# builds (they replace the allocator themselves).
if(NOT MGCD_SANITIZE)
  add_executable(mgcd_core_alloc_tests test_no_allocation.cpp)
  target_link_libraries(mgcd_core_alloc_tests PRIVATE mgcd::core mgcd_warnings GTest::gtest_main)
  gtest_discover_tests(mgcd_core_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "core")
endif()
