#pragma once
/// @file vtu_tree_writer.h
/// Writes an Orthtree to VTK XML unstructured grids (ParaView opens them):
///  - the leaves as VTK_QUAD (9) in 2D or VTK_HEXAHEDRON (12, not voxel) in 3D, corners shared,
///    with Int32 CellData `level` and `point_count`;
///  - the points as a separate file of VTK_VERTEX cells with Int32 PointData `leaf_level`,
///    and then a ParaView collection OUT.pvd of the two (blocks "leaves", "points":
///    vtk_collection.h).
/// All files are written through an OutputTransaction: nothing is left on failure.

#include <string>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::io {

/// The points file that goes with a tree file: "OUT.vtu" -> "OUT_points.vtu" (one dot: ParaView
/// picks its reader by everything after the first dot, vtk_collection.h).
TREEMESH_API std::string points_path_for(const std::string& tree_path);

/// Writes the leaves to `tree_path` and the points to `points_path` (skipped when empty), and
/// with the points the collection collection_path_for(tree_path) of both.
/// @throws IoError when a file cannot be written.
/// `progress` (optional) gets stage "write" with leaves done / total.
template <int Dim>
TREEMESH_API void write_tree_vtu(const tree::Orthtree<Dim>& t, const std::string& tree_path,
                                 const std::string& points_path, const ProgressFn& progress = {});

}  // namespace treemesh::io
