// Mesh a surface with a size function and write .msh: a closed surface (meshes/duct.obj, with
// its named groups) meshed by the 3D mesher (octree, graded BCC lattice, isosurface stuffing),
// once as it is and once with a size function that asks for the finest cells where x > 0;
// written as Gmsh .msh 4.1 (physical groups named after the surface's groups) and read back.
// Exit 0 when the mesh conforms, every dihedral angle is inside the preset's proven range, the
// size function added tets where x > 0 only, and the file reads back to the same mesh.
//   mesh_surface SURFACE OUT.msh
#include <treemesh/check/conformity.h>
#include <treemesh/check/quality.h>
#include <treemesh/io/mesh_file.h>
#include <treemesh/io/surface_reader.h>
#include <treemesh/mesh3d/mesh3d.h>
#include <treemesh/surface/surface_check.h>

#include <cstdio>
#include <limits>

int main(int argc, char** argv) {
  namespace mesh = treemesh::mesh;
  if (argc < 3) {
    std::fprintf(stderr, "usage: mesh_surface SURFACE OUT.msh\n");
    return 2;
  }
  const mesh::TriangleSurface s = treemesh::io::read_surface(argv[1]);
  mesh::check_closed_surface(s);  // throws InputError naming the defect
  mesh::Mesh3dParams params;
  params.min_size = 0.0625;
  const mesh::TetMesh plain = mesh::mesh_surface(s, params);
  params.size_function = [](const treemesh::Vec<3>& x) {
    return x[0] > 0 ? 0.0625 : std::numeric_limits<double>::infinity();
  };
  mesh::Mesh3dStats st;
  const mesh::TetMesh m = mesh::mesh_surface(s, params, &st);
  treemesh::io::write_mesh(m, argv[2]);
  const mesh::TetMesh back = treemesh::io::read_mesh<3>(argv[2]);

  // Tets whose centroid has x > 0, with and without the size function.
  const auto right_of = [](const mesh::TetMesh& t) {
    std::size_t n = 0;
    for (const auto& c : t.cells)
      n +=
          t.vertices[c[0]][0] + t.vertices[c[1]][0] + t.vertices[c[2]][0] + t.vertices[c[3]][0] > 0;
    return n;
  };
  const std::size_t right = right_of(m), plain_right = right_of(plain);
  const std::size_t left = m.cells.size() - right, plain_left = plain.cells.size() - plain_right;
  const mesh::QualityReport q = mesh::quality_report(m);
  const auto& preset = params.stuffing.preset;
  const bool in_range =
      q.min_angle >= preset.min_dihedral - 1e-9 && q.max_angle <= preset.max_dihedral + 1e-9;
  const auto conforming = mesh::is_conforming(m);
  std::printf("without the size function: %zu tets in x > 0, %zu elsewhere\n", plain_right,
              plain_left);
  std::printf(
      "with it: %zu tets in x > 0, %zu elsewhere; finest side %g, dihedral %.2f .. %.2f "
      "degrees (proven %g .. %g)\n",
      right, left, st.finest_side, q.min_angle, q.max_angle, preset.min_dihedral,
      preset.max_dihedral);
  std::printf("is_conforming %s; %s read back: %zu tets, groups",
              conforming.ok ? "ok" : conforming.message.c_str(), argv[2], back.cells.size());
  for (const auto& [tag, name] : back.marker_names) std::printf(" %s", name.c_str());
  std::printf("\n");
  const bool ok = conforming.ok && in_range && right > plain_right + plain_right / 10 &&
                  left == plain_left && back.cells == m.cells && back.vertices == m.vertices &&
                  back.marker_names == m.marker_names;
  return ok ? 0 : 1;
}
