#pragma once
// treemesh-mpi mesh: options and the run (every rank calls it; collective).

#include <CLI/CLI.hpp>
#include <string>

namespace treemesh::cli {

struct MpiMeshOptions {
  std::string input, output;
  std::string gather;  ///< --gather: the whole mesh in one file, written by rank 0
  double min_size = 0, max_size = 0;
  int threads = 1;  ///< per rank (the ranks share the machine's cores)
  bool stats = false;
};

void add_mpi_mesh_options(CLI::App& cmd, MpiMeshOptions& o);

/// Returns the exit code; throws the library's exceptions (run_guarded maps them).
int run_mpi_mesh(const MpiMeshOptions& o);

}  // namespace treemesh::cli
