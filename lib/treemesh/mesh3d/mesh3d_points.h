#pragma once
/// @file mesh3d_points.h
/// The 3D mesher for point sets (docs/mesh3d.md, "Point sets"): the domain is the points'
/// bounding box enlarged by `margin` (or a given closed surface), meshed by mesh_surface with
/// the octree also refined around the points (bucket capacity 1, down to the finest level);
/// with points_as_vertices every point inside the domain becomes a mesh vertex
/// (point_vertices.h: TetGen meshes a cavity around the points).
///
///   points -> domain (enlarged box | surface) -> mesh_surface(refine_points) -> [insert points]
///   -> [smooth (mesh.smooth): with points_as_vertices only the cavity's Steiner vertices move]

#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/mesh3d/point_vertices.h"

namespace treemesh::mesh {

struct PointMesh3dParams {
  Mesh3dParams mesh;    ///< sizes, preset, progress; refine_points is set to the points
  double margin = 0.1;  ///< box domain: grown by margin * its larger side on every side
  bool points_as_vertices = false;
  PointVertexParams vertices;
};

struct PointMesh3dStats {
  Mesh3dStats mesh;
  PointVertexStats vertices;  ///< points_as_vertices only
  double vertices_s = 0;
};

/// The box [lo - g, hi + g] of the points' bounding box (g = margin * its larger side), its
/// sides snapped outward to multiples of the default finest side (so that they lie on lattice
/// planes and the mesh boundary is the box exactly, at the default size or any finer power of
/// two), as a closed, outward surface of 12 triangles, tagged by side: 0 xmin, 1 xmax, 2 ymin, 3
/// ymax, 4 zmin, 5 zmax (tag_names). @throws InputError for no points or a non-finite coordinate
/// (naming the point), ParameterError for margin <= 0.
TREEMESH_API TriangleSurface enlarged_box_surface(const std::vector<Vec<3>>& points, double margin);

/// Meshes the domain of a point set: inside `domain` when given (closed: check_closed_surface),
/// else inside enlarged_box_surface(points, margin). @throws as mesh_surface and
/// insert_points_as_vertices.
TREEMESH_API TetMesh mesh_points(const std::vector<Vec<3>>& points, const TriangleSurface* domain,
                                 const PointMesh3dParams& params = {},
                                 PointMesh3dStats* stats = nullptr);

}  // namespace treemesh::mesh
