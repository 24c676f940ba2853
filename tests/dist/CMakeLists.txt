# dist tests (label "mpi"): one executable run by mpirun at 1, 2, 3 and 4 ranks
# (--oversubscribe: more ranks than cores). OpenMPI refuses to run as root unless told.
add_executable(mgcd_dist_tests
  main.cpp
  test_balance.cpp
  test_brick_grid.cpp
  test_distributed_simulation.cpp
  test_ghost_rule.cpp
  test_global.cpp
  test_migrate.cpp
)
target_link_libraries(mgcd_dist_tests PRIVATE mgcd::dist mgcd::dem mgcd_warnings GTest::gtest)
# The one-process references are dem internals (the renumbering).
target_include_directories(mgcd_dist_tests PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
foreach(np 1 2 3 4)
  add_test(NAME dist.ranks_${np}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe ${MPIEXEC_PREFLAGS}
            $<TARGET_FILE:mgcd_dist_tests> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(dist.ranks_${np} PROPERTIES LABELS "mpi" TIMEOUT 300
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# Development benchmark (not a test): steps per second, ghosts and bytes of a distributed run.
add_executable(mgcd_dist_throughput dist_throughput.cpp)
target_link_libraries(mgcd_dist_throughput PRIVATE mgcd::dist mgcd::io mgcd_warnings)
