// A downstream program built against the installed treemesh (find_package): balances a quadtree
// and meshes a closed surface (a cube made in code) with the 3D mesher, then checks both with
// the library's validators and the mesh's volume, and catches an error the library throws by
// its type (the exception classes' typeinfo is exported: core/export.h). Exit 0 when
// everything holds.
#include <treemesh/check/conformity.h>
#include <treemesh/check/quality.h>
#include <treemesh/core/error.h>
#include <treemesh/mesh3d/mesh3d.h>
#include <treemesh/surface/surface_check.h>
#include <treemesh/tree/balance.h>
#include <treemesh/tree/orthtree.h>
#include <treemesh/tree/validate.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

bool quadtree_ok() {
  std::vector<treemesh::Vec<2>> pts{{0.1, 0.1}, {0.11, 0.1}, {0.9, 0.8}, {0.5, 0.5}};
  auto t = treemesh::tree::Quadtree::build(pts);
  treemesh::tree::balance(t);
  return treemesh::tree::is_valid(t).ok &&
         treemesh::tree::is_balanced(t, treemesh::tree::BalanceKind::face).ok;
}

/// The unit cube's surface, outward, two triangles a side.
treemesh::mesh::TriangleSurface cube() {
  treemesh::mesh::TriangleSurface s;
  for (int i = 0; i < 8; ++i)
    s.vertices.push_back({double(i & 1), double(i >> 1 & 1), double(i >> 2)});
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int f = 0; f < 6; ++f) {
    const auto* q = quads[f];
    s.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    s.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
    s.triangle_tag.insert(s.triangle_tag.end(), 2, f);
  }
  return s;
}

/// An open surface (the cube without its last face) is refused with an InputError, caught here
/// by its type and by its base class.
bool open_surface_refused() {
  treemesh::mesh::TriangleSurface s = cube();
  s.triangles.resize(10);
  s.triangle_tag.resize(10);
  try {
    treemesh::mesh::check_closed_surface(s);
  } catch (const treemesh::InputError&) {
    try {
      throw;
    } catch (const treemesh::Error&) {
      return true;
    }
  }
  return false;
}

}  // namespace

int main() {
  namespace mesh = treemesh::mesh;
  const mesh::TriangleSurface s = cube();
  mesh::check_closed_surface(s);
  const mesh::TetMesh m = mesh::mesh_surface(s, {.min_size = 0.25});
  double volume = 0;
  for (std::size_t c = 0; c < m.cells.size(); ++c) volume += mesh::cell_quality(m, c).measure;
  const bool mesh_ok = mesh::is_conforming(m).ok && std::abs(volume - 1.0) < 0.1;
  const bool refused = open_surface_refused();
  std::printf("quadtree %s; cube: %zu tets, volume %.4f, %s; open surface %s\n",
              quadtree_ok() ? "ok" : "FAILED", m.cells.size(), volume, mesh_ok ? "ok" : "FAILED",
              refused ? "refused" : "NOT REFUSED");
  return quadtree_ok() && mesh_ok && refused ? 0 : 1;
}
