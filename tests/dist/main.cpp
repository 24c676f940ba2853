// The dist tests' main: MPI for the whole run, one thread per rank (ranks oversubscribe the
// cores; MGCD_TEST_THREADS=N gives each rank N), GoogleTest's output from rank 0 only (every
// rank runs every test; a failure on any rank fails mpirun's exit code).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "mgcd/core/parallel.hpp"
#include "mgcd/dist/comm.hpp"

int main(int argc, char** argv) {
  mgcd::dist::Runtime mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  const char* t = std::getenv("MGCD_TEST_THREADS");
  mgcd::par::ThreadLimit threads(t != nullptr ? std::max(1, std::atoi(t)) : 1);
  if (mgcd::dist::Comm::world().rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
