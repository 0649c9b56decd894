// treemesh-mpi: the distributed 3D mesher's command line (docs/distributed.md), started with
// `mpirun -n P treemesh-mpi mesh SURFACE -o OUT.pvtu`. Every rank reads the surface and runs the
// same collective stages; rank 0 alone prints. Exit codes as the serial CLI's (docs/cli.md):
// 0 ok, 2 usage, 3 invalid input, 4 I/O, 1 internal; every rank returns the same code.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "../treemesh/cli_support.h"
#include "mpi_mesh.h"
#include "treemesh/distributed/p4est_session.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // Only rank 0 speaks (usage, errors, stats): the others would repeat it P - 1 times.
  if (rank != 0) {
    std::cerr.rdbuf(nullptr);
    std::cout.rdbuf(nullptr);
  }
  CLI::App app{"treemesh-mpi: the 3D mesher on p4est and MPI (start with mpirun -n P)"};
  app.set_version_flag("--version", std::string("treemesh-mpi 0.1.0"));
  app.require_subcommand(1);
  treemesh::cli::MpiMeshOptions o;
  auto* mesh = app.add_subcommand(
      "mesh",
      "mesh the inside of a closed surface: the tets of `treemesh mesh` at the same "
      "finest side, with its "
      "regions, boundary markers and group names, written as one binary "
      ".vtu piece per rank (-o OUT.pvtu) and/or one file through rank 0 "
      "(--gather OUT.msh|OUT.vtu|...)");
  treemesh::cli::add_mpi_mesh_options(*mesh, o);
  int code = treemesh::cli::kOk;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    code = app.exit(e);
    if (code != 0) code = treemesh::cli::kUsage;
    MPI_Finalize();
    return code;
  }
  {
    treemesh::distributed::P4estSession session(MPI_COMM_WORLD);
    code = treemesh::cli::run_guarded([&] { return treemesh::cli::run_mpi_mesh(o); });
  }
  // A rank that failed alone (an I/O error on its piece) fails everyone: the largest code.
  int worst = code;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
