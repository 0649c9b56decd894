#pragma once
/// @file solution_writer.h
/// Finite-element fields to a VTK XML UnstructuredGrid (.vtu) that ParaView opens: the cells of
/// a P1 or P2 dof map (fem/dof_map.h) with any number of Float64 PointData arrays, one value
/// per dof.
///
///   order  points                         cells (VTK type)
///   1      the mesh vertices              VTK_TRIANGLE (5) / VTK_TETRA (10)
///   2      vertices, then edge midpoints  VTK_QUADRATIC_TRIANGLE (22) / VTK_QUADRATIC_TETRA (24),
///                                         nodes in VTK's order (fem/lagrange_element.h)
///
/// Points are (x, y, 0) in 2D; Int32 CellData `region` when the mesh has one per cell. Binary
/// appended data, zlib-compressed; all or nothing (io/atomic_file.h).

#include <string>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::io {

/// A named point field: one value per dof.
struct PointField {
  std::string name;
  std::vector<double> values;
};

/// Writes the dof map's cells and `fields` to `path` (any extension is written as .vtu).
/// @throws InputError when a field does not have one value per dof or two fields share a name;
/// IoError when the file cannot be written. O(#dofs #fields + #C).
template <int Dim>
TREEMESH_API void write_solution_vtu(const mesh::SimplexMesh<Dim>& m, const fem::DofMap<Dim>& dofs,
                                     const std::vector<PointField>& fields,
                                     const std::string& path);

}  // namespace treemesh::io
