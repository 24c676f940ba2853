# mgcd::dist — the MPI spatial decomposition: the process group (the only code that includes
# mpi.h), brick grids, global decisions and renumbering, particle records, migration and ghost
# exchange. Above dem, below io (docs/architecture.md "dist/: the MPI decomposition"); built when
# MGCD_MPI is on.
add_library(mgcd_dist
  src/balance.cpp
  src/brick_grid.cpp
  src/bundle.cpp
  src/comm.cpp
  src/distributed_simulation.cpp
  src/ghost_rule.cpp
  src/global_decisions.cpp
  src/global_order.cpp
  src/migrate.cpp
  src/rank_partition.cpp
)
add_library(mgcd::dist ALIAS mgcd_dist)
set_target_properties(mgcd_dist PROPERTIES EXPORT_NAME dist OUTPUT_NAME mgcd_dist)
target_include_directories(mgcd_dist
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(mgcd_dist PUBLIC cxx_std_20)
# MPI is private: no public header includes mpi.h.
target_link_libraries(mgcd_dist PUBLIC mgcd::dem PRIVATE MPI::MPI_CXX mgcd_warnings mgcd_fp)
install(TARGETS mgcd_dist EXPORT mgcdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mgcd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
