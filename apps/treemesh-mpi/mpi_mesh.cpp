// treemesh-mpi mesh (mpi_mesh.h): surface -> band forest on p4est -> per-rank lattice and
// stuffing -> pieces + .pvtu -> [--stats].
#include "mpi_mesh.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "../treemesh/cli_support.h"
#include "treemesh/core/error.h"
#include "treemesh/core/threads.h"
#include "treemesh/distributed/band_forest.h"
#include "treemesh/distributed/collective.h"
#include "treemesh/distributed/pvtu_writer.h"
#include "treemesh/distributed/rank_mesh.h"
#include "treemesh/distributed/rank_tags.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/vtk_collection.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::cli {

void add_mpi_mesh_options(CLI::App& cmd, MpiMeshOptions& o) {
  cmd.add_option("SURFACE", o.input, "closed triangle surface (.off .obj .stl .ply ...)")
      ->required();
  cmd.add_option("-o,--output", o.output,
                 "OUT.pvtu: one piece per rank, OUT_NNNN.vtu (tets; region, quality, rank, gid) "
                 "and OUT_NNNN_boundary.vtu (facets; marker), binary; OUT.pvtu, "
                 "OUT_boundary.pvtu and OUT.pvd (both) index them");
  cmd.add_option("--gather", o.gather,
                 "also (or instead of -o) the whole mesh in one file written by rank 0, in the "
                 "format of its extension as `treemesh mesh` writes it (.vtu .msh .node .mesh); "
                 "rank 0 then holds the whole mesh");
  cmd.add_option("--min-size", o.min_size,
                 "bound on the finest cell side (default: largest extent / 32)")
      ->check(number_in(0, INFINITY));
  cmd.add_option("--max-size", o.max_size, "largest cell side (default: none)")
      ->check(number_in(0, INFINITY));
  cmd.add_option("--threads", o.threads,
                 "threads per rank for the lattice and stuffing (default 1; 0: all cores)")
      ->check(CLI::Range(0, 1 << 16));
  cmd.add_flag("--stats", o.stats, "print a JSON object of counts, times and memory per rank");
}

namespace {
/// Every rank's value on rank 0, as a JSON array.
std::string per_rank(double v) {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<double> all(static_cast<std::size_t>(size));
  MPI_Gather(&v, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  std::string s = "[";
  char buf[32];
  for (std::size_t r = 0; r < all.size(); ++r) {
    std::snprintf(buf, sizeof buf, "%.6g", all[r]);
    s += (r ? ", " : "") + std::string(buf);
  }
  return s + "]";
}
int forest_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}
int forest_size() {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

int run_mpi_mesh_here(const MpiMeshOptions& o) {
  const Stopwatch total;
  PeakMemory peak;
  if (o.output.empty() && o.gather.empty())
    throw ParameterError("nothing to write: give -o OUT.pvtu, --gather FILE or both");
  if (!o.output.empty()) check_output_directory(o.output);
  if (!o.gather.empty()) check_output_directory(o.gather);
  if (!o.output.empty() && !o.gather.empty()) {
    // The gathered file and its companions must not be one of the pieces' files.
    namespace fs = std::filesystem;
    const auto same = [](const std::string& a, const std::string& b) {
      return fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
    };
    std::vector<std::string> ours = {o.output, distributed::boundary_pvtu_path(o.output),
                                     distributed::collection_pvd_path(o.output)};
    for (int r = 0; r < forest_size(); ++r) {
      ours.push_back(distributed::piece_path(o.output, r));
      ours.push_back(io::boundary_vtu_path_for(ours.back()));
    }
    const std::vector<std::string> theirs = {o.gather, io::boundary_vtu_path_for(o.gather),
                                             io::collection_path_for(o.gather)};
    for (const auto& a : ours)
      for (const auto& b : theirs)
        if (same(a, b))
          throw ParameterError("--gather " + o.gather + " would overwrite " + a +
                               ", a file of -o " + o.output + ": give it another name");
  }
  mesh::TriangleSurface s;
  distributed::collectively(MPI_COMM_WORLD, [&] {
    s = io::read_surface(o.input);
    mesh::check_closed_surface(s);
  });
  const mesh::SurfaceIndex index(s);
  const Box<3> bb = index.bbox();
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, bb.hi[a] - bb.lo[a]);
  if (!(extent > 0)) throw InputError("the surface is flat or a point: nothing to mesh");
  const double h_req = o.min_size > 0 ? o.min_size : extent / mesh::kDefaultCellsAcross;
  const mesh::BandRoot root = mesh::band_root(bb, h_req);
  mesh::BandRefineParams rp;
  rp.origin = root.origin;
  rp.side = root.side;
  rp.depth = root.depth;
  rp.max_size = o.max_size;

  const Stopwatch forest_clock;
  const distributed::BandForest forest(MPI_COMM_WORLD, index, rp);
  const double forest_s = forest_clock.seconds();
  distributed::RankMesh rm = distributed::mesh_rank(forest, index);
  if (rm.global_cells == 0)
    throw InputError("the surface encloses no lattice tet at cell size " +
                     std::to_string(root.finest_side) + ": lower min_size");
  const Stopwatch tags_clock;
  const std::size_t regions = distributed::tag_rank_mesh(MPI_COMM_WORLD, rm, s, index);
  const double tags_s = tags_clock.seconds();
  const Stopwatch write_clock;
  if (!o.output.empty()) distributed::write_pvtu(MPI_COMM_WORLD, o.output, rm);
  const double write_s = write_clock.seconds();
  const Stopwatch gather_clock;
  if (!o.gather.empty()) {
    mesh::TetMesh whole;
    distributed::collectively(MPI_COMM_WORLD,
                              [&] { whole = distributed::gather_mesh(MPI_COMM_WORLD, rm); });
    distributed::collectively(MPI_COMM_WORLD, [&] {
      if (forest_rank() == 0) io::write_mesh(whole, o.gather);
    });
  }
  const double gather_s = gather_clock.seconds();
  std::int64_t facets = static_cast<std::int64_t>(rm.mesh.boundary.size()), all_facets = 0;
  MPI_Allreduce(&facets, &all_facets, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);

  if (o.stats) {
    // Collective: every rank computes every field.
    const std::string leaves = per_rank(static_cast<double>(forest.local_leaves()));
    const std::string tets = per_rank(static_cast<double>(rm.mesh.cells.size()));
    const std::string lattice = per_rank(static_cast<double>(rm.lattice_tets));
    const std::string fs = per_rank(forest_s), ls = per_rank(rm.lattice_s);
    const std::string hs = per_rank(rm.halo_s), ps = per_rank(rm.piece_s);
    const std::string cs = per_rank(rm.certify_s);
    const std::string ss = per_rank(rm.stuffing_s), ns = per_rank(rm.numbering_s);
    const std::string ws = per_rank(write_s), ts = per_rank(total.seconds());
    const std::string gs = per_rank(tags_s), gas = per_rank(gather_s);
    const std::string mem = per_rank(peak.bytes());
    std::cout << "{\"ranks\": " << forest_size()
              << ", \"global_leaves\": " << forest.global_leaves()
              << ", \"global_tets\": " << rm.global_cells
              << ", \"global_vertices\": " << rm.global_vertices
              << ", \"global_boundary_facets\": " << all_facets << ", \"regions\": " << regions
              << ", \"depth\": " << rp.depth << ", \"finest_side\": " << root.finest_side
              << ", \"halo_layers\": " << rm.halo_layers << ", \"leaves\": " << leaves
              << ", \"tets\": " << tets << ", \"lattice_tets_with_halo\": " << lattice
              << ", \"forest_s\": " << fs << ", \"lattice_s\": " << ls << ", \"halo_s\": " << hs
              << ", \"piece_s\": " << ps << ", \"certify_s\": " << cs << ", \"tries\": " << rm.tries
              << ", \"stuffing_s\": " << ss << ", \"numbering_s\": " << ns << ", \"tags_s\": " << gs
              << ", \"write_s\": " << ws << ", \"gather_s\": " << gas << ", \"total_s\": " << ts
              << ", \"peak_bytes\": " << mem << "}\n";
  }
  return kOk;
}
}  // namespace

int run_mpi_mesh(const MpiMeshOptions& o) {
  int code = kOk;
  with_threads(o.threads, [&] { code = run_mpi_mesh_here(o); });
  return code;
}

}  // namespace treemesh::cli
