// The MPI test driver: MPI and p4est around GoogleTest. Started by ctest through mpirun
// (tests/CMakeLists.txt, label mpi); every rank runs every test, and the exit code is 0 only if
// every rank passed (a failure on one rank fails the run).
#include <gtest/gtest.h>
#include <mpi.h>

#include "treemesh/distributed/p4est_session.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  ::testing::InitGoogleTest(&argc, argv);
  if (rank != 0) {  // one rank's progress lines are enough; failures print on every rank
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = 0;
  {
    treemesh::distributed::P4estSession session(MPI_COMM_WORLD);
    failed = RUN_ALL_TESTS() != 0;
  }
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}
