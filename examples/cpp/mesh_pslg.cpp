// Mesh a PSLG: a 4 x 2 plate with a square hole and two regions, meshed by the 2D mesher
// (quadtree templates away from the input, constrained Delaunay next to it), checked by the
// validators, its area and angles measured, written as .vtu (+ _boundary.vtu, .pvd).
// Exit 0 when the mesh conforms, keeps the input, covers exactly the plate minus the hole and
// has no angle below 30 degrees.
//   mesh_pslg [OUT.vtu]
#include <treemesh/check/conformity.h>
#include <treemesh/check/quality.h>
#include <treemesh/check/respects_input.h>
#include <treemesh/io/mesh_file.h>
#include <treemesh/mesh2d/mesh2d.h>
#include <treemesh/pslg/pslg_check.h>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  namespace mesh = treemesh::mesh;
  mesh::Pslg p;
  p.vertices = {{0, 0},     {2, 0},     {4, 0},     {4, 2},
                {2, 2},     {0, 2},                               // plate, split at x = 2
                {0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}};  // hole
  p.segments = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0},
                {1, 4}, {6, 7}, {7, 8}, {8, 9}, {9, 6}};
  p.segment_markers = {1, 1, 2, 3, 3, 4, 5, 6, 6, 6, 6};
  p.holes = {{1, 1}};
  p.regions = {{{3, 1}, 2, 0.01}, {{0.2, 0.2}, 1, -1}};  // region 2 with an area bound
  mesh::check_pslg(p);                                   // throws InputError naming the defect
  mesh::Mesh2dStats st;
  const mesh::TriMesh m = mesh::mesh_pslg(p, {.max_size = 0.5}, &st);

  double area = 0;
  for (std::size_t c = 0; c < m.cells.size(); ++c) area += mesh::cell_quality(m, c).measure;
  const mesh::QualityReport q = mesh::quality_report(m);
  const auto conforming = mesh::is_conforming(m);
  const auto kept = mesh::respects_input(m, p);
  std::printf("%zu triangles (%zu from templates), area %.12f, angles %.2f .. %.2f degrees\n",
              m.cells.size(), st.template_triangles, area, q.min_angle, q.max_angle);
  std::printf("is_conforming %s, respects_input %s\n",
              conforming.ok ? "ok" : conforming.message.c_str(),
              kept.ok ? "ok" : kept.message.c_str());
  if (argc > 1) treemesh::io::write_mesh(m, argv[1]);
  const bool ok =
      conforming.ok && kept.ok && std::abs(area - 7.0) < 1e-12 && q.min_angle >= 30 - 1e-9;
  return ok ? 0 : 1;
}
