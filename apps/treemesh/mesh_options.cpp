#include "mesh_options.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_support.h"
#include "treemesh/core/error.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/quadratic_mesh_writer.h"
#include "treemesh/io/vtk_collection.h"

namespace treemesh::cli {

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i])
      return false;
  return true;
}

bool is_surface_file(const std::string& path) {
  for (const char* ext : {".off", ".obj", ".stl", ".smesh", ".msh"})
    if (ends_with(path, ext)) return true;
  if (ends_with(path, ".poly")) {
    // TetGen's 3D .poly: the node header "<#points> <dim> ..." says 3 (Triangle's says 2).
    std::ifstream in(path, std::ios::binary);
    std::string line;
    while (std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream words(line);
      long long n = 0, dim = 0;
      if (!(words >> n)) continue;
      return (words >> dim) && dim == 3;
    }
    return false;
  }
  if (!ends_with(path, ".ply")) return false;
  // A .ply is a surface when its header declares faces ("element face N", N > 0).
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string w0, w1;
    long long count = 0;
    words >> w0 >> w1 >> count;
    if (w0 == "end_header") break;
    if (w0 == "element" && (w1 == "face" || w1 == "tristrips")) return count > 0;
  }
  return false;
}

std::vector<std::string> output_files(const std::string& path, int dim, int order) {
  if (order == 2) {
    if (ends_with(path, ".node") || ends_with(path, ".ele")) {
      const std::string base = path.substr(0, path.rfind('.'));
      return {base + ".node", base + ".ele"};
    }
    return {path};
  }
  if (ends_with(path, ".vtu"))
    return {path, io::boundary_vtu_path_for(path), io::collection_path_for(path)};
  if (ends_with(path, ".node") || ends_with(path, ".ele")) {
    const std::string base = path.substr(0, path.rfind('.'));
    return {base + ".node", base + ".ele", base + (dim == 2 ? ".edge" : ".face")};
  }
  return {path};
}

std::string open_hint(const MeshOptions& o) {
  if (ends_with(o.output, ".vtu"))
    return "Open in ParaView: paraview " +
           (o.order == 1 ? io::collection_path_for(o.output) : o.output);
  // ParaView 5.11 has no reader for .msh or Medit .mesh; Gmsh reads both.
  if (ends_with(o.output, ".msh") || ends_with(o.output, ".mesh"))
    return "Open in Gmsh: gmsh " + o.output;
  return "";  // TetGen's .node/.ele: for TetGen's own tools
}

void check_outputs(const MeshOptions& o, int dim) {
  if (o.order == 2 && ends_with(o.output, ".mesh"))
    throw ParameterError("cannot write " + o.output + " with --order 2: second-order meshes go to "
                         ".vtu, .msh or .node/.ele");
  bool known = false;
  for (const char* ext : {".vtu", ".msh", ".node", ".ele", ".mesh"})
    known = known || ends_with(o.output, ext);
  if (!known)
    throw ParameterError("cannot write " + o.output + ": unknown mesh extension '" +
                         std::filesystem::path(o.output).extension().string() +
                         "' (known: .vtu, .msh, .node, .ele, .mesh)");
  for (const auto& f : output_files(o.output, dim, o.order)) check_output_directory(f);
  if (!o.stats.empty()) check_output_directory(o.stats);
}

template <int Dim>
std::vector<std::string> write_mesh_output(const mesh::SimplexMesh<Dim>& m, const MeshOptions& o,
                                           const mesh::TriangleSurface* surface,
                                           fem::CurvedBoundaryStats* curved,
                                           const std::vector<std::array<double, 3>>* cell_quality,
                                           const std::vector<io::VtuIntArray>* arrays) {
  if (o.order == 2) {
    fem::DofMap<Dim> d = fem::make_dof_map(m, 2);
    if constexpr (Dim == 3) {
      if (surface) {
        const auto st = fem::curve_boundary_onto(d, m, *surface);
        if (curved) *curved = st;
      }
    }
    io::write_quadratic_mesh<Dim>(m, d, o.output);
  } else {
    io::MeshWriteOptions w;
    w.cell_quality = cell_quality;
    if (arrays) w.vtu_arrays = *arrays;
    w.compress = o.compress;
    w.binary = !o.msh_ascii;
    io::write_mesh(m, o.output, w);
  }
  return output_files(o.output, Dim, o.order);
}
template std::vector<std::string> write_mesh_output<2>(const mesh::TriMesh&, const MeshOptions&,
                                                       const mesh::TriangleSurface*,
                                                       fem::CurvedBoundaryStats*,
                                                       const std::vector<std::array<double, 3>>*,
                                                       const std::vector<io::VtuIntArray>*);
template std::vector<std::string> write_mesh_output<3>(const mesh::TetMesh&, const MeshOptions&,
                                                       const mesh::TriangleSurface*,
                                                       fem::CurvedBoundaryStats*,
                                                       const std::vector<std::array<double, 3>>*,
                                                       const std::vector<io::VtuIntArray>*);

}  // namespace treemesh::cli
