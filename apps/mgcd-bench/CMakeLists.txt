# mgcd-bench: the detector benchmark (issue 3), with optional off-the-shelf comparators.
find_package(nlohmann_json CONFIG REQUIRED)
add_executable(mgcd-bench main.cpp cases.cpp runner.cpp report.cpp)
target_link_libraries(mgcd-bench PRIVATE mgcd_app_common nlohmann_json::nlohmann_json)

# Bullet (Debian libbullet-dev ships a double-precision build: same boxes as mgcd, bit for bit).
find_path(MGCD_BULLET_INCLUDE btBulletCollisionCommon.h PATH_SUFFIXES bullet)
find_library(MGCD_BULLET_COLLISION BulletCollision-float64)
find_library(MGCD_BULLET_MATH LinearMath-float64)
if(MGCD_BULLET_INCLUDE AND MGCD_BULLET_COLLISION AND MGCD_BULLET_MATH)
  message(STATUS "mgcd-bench: Bullet found, comparator 'bullet' built")
  target_sources(mgcd-bench PRIVATE bullet_broadphase.cpp)
  target_include_directories(mgcd-bench SYSTEM PRIVATE ${MGCD_BULLET_INCLUDE})
  target_compile_definitions(mgcd-bench PRIVATE MGCD_BENCH_HAVE_BULLET=1 BT_USE_DOUBLE_PRECISION)
  target_link_libraries(mgcd-bench PRIVATE ${MGCD_BULLET_COLLISION} ${MGCD_BULLET_MATH})
else()
  target_compile_definitions(mgcd-bench PRIVATE MGCD_BENCH_HAVE_BULLET=0)
endif()

# CGAL's box intersection is header-only.
find_path(MGCD_CGAL_INCLUDE CGAL/box_intersection_d.h)
if(MGCD_CGAL_INCLUDE)
  message(STATUS "mgcd-bench: CGAL found, comparator 'cgal' built")
  target_sources(mgcd-bench PRIVATE cgal_box_intersection.cpp)
  target_compile_definitions(mgcd-bench PRIVATE MGCD_BENCH_HAVE_CGAL=1)
  # CGAL headers do not build warning-free under -Wpedantic -Werror.
  set_source_files_properties(cgal_box_intersection.cpp PROPERTIES COMPILE_OPTIONS "-Wno-error")
else()
  target_compile_definitions(mgcd-bench PRIVATE MGCD_BENCH_HAVE_CGAL=0)
endif()
install(TARGETS mgcd-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Google Benchmark micro-benchmarks of the kernels (they include core's internal headers).
find_package(benchmark CONFIG REQUIRED)
add_executable(mgcd-bench-kernels micro_kernels.cpp)
target_include_directories(mgcd-bench-kernels PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(mgcd-bench-kernels PRIVATE mgcd::core benchmark::benchmark mgcd_warnings)
