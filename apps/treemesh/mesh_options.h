#pragma once
// Options of `treemesh mesh` (2D: cmd_mesh.cpp, 3D: cmd_mesh3d.cpp) and the helpers both use:
// which files an output name stands for, and the checks made before any work.

#include <array>
#include <string>
#include <vector>

#include "treemesh/fem/curved_boundary.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/point_reader.h"

namespace treemesh::cli {

struct MeshOptions {
  std::string input, output, stats, domain;
  double max_size = 0;
  double min_angle = 30;      // 2D: strip refinement target
  double margin = 0.1;        // 2D point sets
  double min_size = 0;        // 3D: finest (band) cell side bound
  int thin_levels = 0;        // 3D: local refinement levels below the finest (thin parts)
  double max_deviation = 0;   // 3D, with thin_levels: refine where the surface bends more
  bool close_features = false;  // 3D exact, with thin_levels: refine where curves come close
  int retry_levels =
      2;  // 3D exact, thin_levels 0: again with this refinement where features are missed
  int release_rounds = 3;  // 3D exact: features released where tets leave the proven range
  std::string preset = "min_dihedral_safe";  // 3D: stuffing preset
  int order = 1;              // 2: 6-node triangles / 10-node tets (midpoints on straight edges)
  int threads = 0;            // the parallel stages' threads (0: all cores)
  bool convex_hull = false, quiet = false, no_check = false;
  bool points_as_vertices = false;  // 3D point sets
  bool smooth = false;              // 3D: the optional smoothing pass
  std::string cavity_tetgen = "pq1.414";  // 3D point sets: TetGen switches of the cavity
  std::string boundary;        // 3D: "smooth" or "exact" ("": not given, smooth)
  double feature_angle = 30;   // 3D exact: crease threshold, degrees (0: off)
  std::string feature_edges;   // 3D exact: file of extra feature edges
  bool compress = false;       // .vtu: zlib-compressed through VTK (default: raw binary)
  bool msh_ascii = false;      // .msh: ASCII (default: binary MSH 4.1)
  std::size_t max_tets = 0;    // 3D: refuse meshes with more tets (0: no limit)
  std::string max_memory;      // 3D: refuse runs estimated to need more ("": 80% of RAM)
};

/// Case-insensitive suffix test (suffix in lower case).
bool ends_with(const std::string& s, const std::string& suffix);

/// Is INPUT a closed-surface file for the 3D mesher (.off .obj .stl .smesh .msh, a .ply with
/// faces or triangle strips, or a .poly whose node header says dimension 3: TetGen's)?
bool is_surface_file(const std::string& path);

/// The files write_mesh (order 1) or write_quadratic_mesh (order 2) writes for `path` in
/// dimension `dim` (mesh_writer.h, quadratic_mesh_writer.h tables).
std::vector<std::string> output_files(const std::string& path, int dim, int order = 1);

/// The summary's last words on where to look at o.output: "Open in ParaView: paraview OUT.pvd"
/// (volume + boundary; OUT.vtu for a second-order mesh), "Open in Gmsh: gmsh OUT" for .msh and
/// .mesh (ParaView 5.11 reads neither), empty for TetGen's .node/.ele.
std::string open_hint(const MeshOptions& o);

/// Refuses, before the meshing (which may be long), outputs that write_mesh or the stats would
/// refuse after it: an unknown mesh extension (ParameterError, write_mesh's wording) and a
/// missing directory (IoError).
void check_outputs(const MeshOptions& o, int dim);

/// Writes m to o.output at o.order (1: io::write_mesh; 2: io::write_quadratic_mesh of the P2
/// dof map, in 3D with the boundary midpoints on `surface` when given: fem/curved_boundary.h,
/// reported in `curved`) and returns the files written.
/// `cell_quality`: the .vtu's min_angle, max_angle and quality per cell when the caller has them
/// (io::MeshWriteOptions::cell_quality); `arrays`: extra .vtu arrays (vtu_arrays).
template <int Dim>
std::vector<std::string> write_mesh_output(
    const mesh::SimplexMesh<Dim>& m, const MeshOptions& o,
    const mesh::TriangleSurface* surface = nullptr, fem::CurvedBoundaryStats* curved = nullptr,
    const std::vector<std::array<double, 3>>* cell_quality = nullptr,
    const std::vector<io::VtuIntArray>* arrays = nullptr);

/// Runs the 3D mesher (cmd_mesh3d.cpp) on the surface file o.input (points == nullptr) or on a
/// 3D point set already read from it in read_s seconds; returns the exit code.
int run_mesh3d(const MeshOptions& o, const io::PointSet* points, double read_s);

}  // namespace treemesh::cli
