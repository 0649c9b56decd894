#pragma once
/// @file tet_regions.h
/// Region ids of a tet mesh: one per connected component (tets linked through shared faces).

#include <cstddef>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

/// Sets m.cell_region to the index of each tet's face-connected component, numbered by
/// decreasing volume (region 0 is the largest solid). Returns the number of regions.
/// For the 3D mesher this is one region per enclosed solid of the input (a solid with cavities
/// is one region); parts joined or split by the lattice resolution follow the mesh. O(#C log #C).
TREEMESH_API std::size_t label_tet_regions(TetMesh& m);

}  // namespace treemesh::mesh
