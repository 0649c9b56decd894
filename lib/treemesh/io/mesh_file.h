#pragma once
/// @file mesh_file.h
/// Simplex meshes to and from files: the front door of the mesh formats (one file each:
/// vtu_mesh_format.cpp, msh_format.cpp, node_format.cpp, medit_format.cpp). The format is chosen by
/// the extension (case-insensitive):
///
/// | extension     | format                   | files written                                   |
/// |---------------|--------------------------|-------------------------------------------------|
/// | .vtu          | VTK XML UnstructuredGrid | OUT.vtu, and OUT_boundary.vtu (boundary_file)   |
/// |               |                          | with OUT.pvd naming both (collection_file)      |
/// | .msh          | Gmsh MSH 4.1 (binary)    | OUT.msh                                         |
/// | .node / .ele  | Triangle (2D) / TetGen   | BASE.node, BASE.ele, and BASE.edge (2D) or      |
/// |               | (3D)                     | BASE.face (3D) (boundary_file)                  |
/// | .mesh         | Medit ASCII              | OUT.mesh                                        |
///
/// What each format holds:
///
/// - .vtu: points (x, y, 0) in 2D; cells VTK_TRIANGLE (5) / VTK_TETRA (10) in mesh order; Int32
///   CellData `region`; Float64 CellData `min_angle`, `max_angle` (degrees: interior angles in 2D,
///   dihedral angles in 3D) and `quality` (the radius ratio Dim r / R, 1 = equilateral / regular,
///   0 = degenerate: quality.h) when quality_data. OUT_boundary.vtu has all the vertices (same
///   numbering as OUT.vtu) and the boundary facets as VTK_LINE (3) / VTK_TRIANGLE (5) cells in
///   `boundary` order with Int32 CellData `marker`. Raw appended binary data (header_type
///   UInt64; Int32 connectivity and offsets, Int64 beyond 2^31 - 1) written directly, or with
///   MeshWriteOptions::compress zlib-compressed through VTK's writer.
///   Named tags: one Int32 FieldData array per name, called by the name, holding (tag, dim):
///   dim = Dim for a region, Dim - 1 for a marker (what meshio calls field_data for Gmsh's
///   physical groups; a name used by a region and a marker gets " (marker)" the second time).
///   The boundary file carries the markers' arrays. MeshWriteOptions::vtu_arrays adds the
///   caller's integer arrays to OUT.vtu (CellData or PointData, e.g. a distributed piece's
///   `rank` and global vertex id `gid`), after the writer's own. OUT.pvd is a ParaView collection
///   of the two (blocks "volume" and "boundary": vtk_collection.h); the boundary file's name has
///   one dot only, as ParaView picks a reader by everything after the first dot.
/// - .msh (MSH 4.1, binary `$MeshFormat 4.1 1 8`, little-endian, or with MeshWriteOptions::binary
///   false ASCII `4.1 0 8`): the tag scheme, chosen so that meshio (and
///   Gmsh) keep both tags as `gmsh:physical` and `gmsh:geometrical`:
///
///     what                      entity (dim, tag)          physical group (dim, tag)  name
///     cells of region r         (Dim, r + 1)               (Dim, r + 1)               name or
///     "region_r" facets of marker k        (Dim - 1, k + 1)           (Dim - 1, k + 1) name or
///     "marker_k"
///
///   so regions and markers must be >= 0 (tags are positive). The name is the mesh's
///   region_names / marker_names entry (simplex_mesh.h). Nodes: one block on the first
///   region's entity, node tag = vertex index + 1. Elements: one block per region (type 2
///   triangle / 4 tetrahedron), then one per marker (type 1 line / 2 triangle); element tag =
///   cell index + 1 for cells, #C + facet index + 1 for facets (the blocks group by tag, the
///   element tags keep the mesh order, and read_mesh restores it).
/// - .node/.ele/.edge/.face: Triangle's and TetGen's formats, numbered from 1 (Triangle's
///   default). BASE.node "V Dim 0 0" then "i x y [z]"; BASE.ele "C Dim+1 1" then
///   "i v0 .. vDim region" (the region is the one regional attribute); BASE.edge / BASE.face
///   "B 1" then "i v0 .. v(Dim-1) marker". A first line "# ..." says what the file is; then
///   the name table: a comment line `# region R "NAME"` (in .ele) / `# marker K "NAME"` (in
///   .edge / .face) per named tag.
/// - .mesh (Medit, `MeshVersionFormatted 2`, numbered from 1): Dimension, Vertices (ref 0),
///   Triangles (2D) / Tetrahedra (3D) with ref = region, Edges (2D) / Triangles (3D) for the
///   boundary with ref = marker, End. Empty sections are left out. The name table, as for
///   .node, follows Dimension: `# region R "NAME"` and `# marker K "NAME"` comment lines.
///
/// Names in every format: '"', '<', '>', '&' and control characters become '_'.
///
/// Coordinates in the text formats are the shortest decimal strings that read back to the same
/// doubles (std::to_chars), so every format round-trips coordinates exactly.
///
/// Reading (`read_mesh`, for meshes that are ours or not) accepts all four formats (.vtu raw,
/// base64 or compressed; .msh 4.1 ASCII or binary little-endian with 8-byte size_t) and MSH 2.2
/// ASCII: triangles and tetrahedra become cells, the facets of dimension Dim - 1 (lines in 2D,
/// triangles in 3D) become the boundary; cell orientation is kept as in the file (an inverted
/// cell is the checkers' business: conformity.h, quality.h). Region and marker, per format:
///
///     .vtu    CellData `region` (cells) / `marker` (facets), else the other one, else 0; the
///             facets come from OUT.vtu itself and from OUT_boundary.vtu when that file exists
///     .msh    physical tag - 1, or entity (elementary) tag - 1 when the element has none;
///             elements sorted by element tag (stable), nodes in file order
///     .node   first regional attribute of .ele rounded (0 without); marker of .edge / .face
///             (0 without); the numbering (0 or 1) is that of the first vertex of .node;
///             BASE.edge / BASE.face are read when they exist
///     .mesh   ref
///
/// Names: .msh $PhysicalNames and the .vtu FieldData above are read back into region_names /
/// marker_names; the comment tables of .node and .mesh are not (they are for people).
///
/// Elements of other kinds (points, quadrilaterals, hexahedra, quadratic elements, ...) are
/// skipped unless they have the mesh's dimension, which is an InputError.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::io {

/// An integer array the caller adds to a .vtu (MeshWriteOptions::vtu_arrays): CellData with one
/// value per cell, or PointData with one per vertex. Exactly one of int32 / int64 is set (VTK
/// type Int32 / Int64); the values are not owned and must live until write_mesh returns.
struct VtuIntArray {
  std::string name;        ///< not empty, not one of the writer's own (region, min_angle, ...)
  bool per_point = false;  ///< PointData, one value per vertex; false: CellData, one per cell
  const std::vector<std::int32_t>* int32 = nullptr;
  const std::vector<std::int64_t>* int64 = nullptr;
};

/// Options of `write_mesh`.
struct MeshWriteOptions {
  /// Also write the boundary facets to their own file: OUT_boundary.vtu beside a .vtu,
  /// BASE.edge (2D) / BASE.face (3D) beside a .node (default true). .msh and .mesh always hold
  /// the boundary facets.
  bool boundary_file = true;
  /// .vtu: write the cell data min_angle, max_angle and quality besides region (default true).
  bool quality_data = true;
  /// .vtu with boundary_file: also write OUT.pvd, the ParaView collection of OUT.vtu and
  /// OUT_boundary.vtu (default true).
  bool collection_file = true;
  /// .vtu: those three values per cell when the caller has them already (#cells entries, in that
  /// order; nullptr: the writer computes them, check/quality.h).
  const std::vector<std::array<double, 3>>* cell_quality = nullptr;
  /// .vtu: zlib-compressed appended data through VTK's writer (default false: raw appended
  /// binary, written directly).
  bool compress = false;
  /// .msh: binary MSH 4.1 (default true; false: ASCII).
  bool binary = true;
  /// .vtu: extra integer arrays of OUT.vtu (not of the boundary file), in this order after the
  /// writer's own (raw or compressed alike). The other formats ignore them.
  std::vector<VtuIntArray> vtu_arrays;
};

/// Writes `m` to `path` in the format of its extension (table above), all or nothing
/// (io/atomic_file.h): every file of the format is written to a temporary name and renamed at
/// the end.
/// @throws ParameterError for an unknown extension; InputError when the mesh is unusable (array
/// sizes differ, a cell or facet names a vertex that does not exist, a coordinate is not
/// finite, a negative region or marker in .msh, a vtu_arrays entry whose size is not the cell or
/// vertex count); ParameterError for a vtu_arrays entry without values, with both, or with an
/// empty, reserved or repeated name; IoError when a file cannot be written.
/// O(#V + #C + #B).
template <int Dim>
TREEMESH_API void write_mesh(const mesh::SimplexMesh<Dim>& m, const std::string& path,
                             const MeshWriteOptions& options = {});

/// The boundary companion of a .vtu mesh: "DIR/OUT.vtu" -> "DIR/OUT_boundary.vtu" (any other
/// extension is kept and "_boundary.vtu" appended; vtk_collection.h says why not a dot).
TREEMESH_API std::string boundary_vtu_path_for(const std::string& vtu_path);

/// Reads a mesh of dimension Dim from `path` (.vtu, .msh 4.1 ASCII or binary / 2.2 ASCII, .node
/// or .ele, .mesh).
/// In 2D the file's z coordinates must all be equal (they are dropped).
/// @throws ParameterError for an unknown extension; IoError when a file cannot be opened or
/// read; ParseError ("FILE:LINE: what") for malformed content (bad numbers, counts, indices,
/// binary .msh other than 4.1 little-endian, an unsupported MSH version); InputError when the file
/// holds a mesh of the other dimension, a surface (2D triangles whose z varies), elements of
/// dimension Dim that are not simplices, or no cells of dimension Dim at all while it has some of
/// another. O(file size) (plus the element sort for .msh).
template <int Dim>
TREEMESH_API mesh::SimplexMesh<Dim> read_mesh(const std::string& path);

/// The dimension of the mesh in `path`: 3 when it has tetrahedra (or, without triangles, other
/// 3D cells); 2 when it has triangles (or other 2D cells) and no tetrahedra, and all its z
/// coordinates are equal (a triangle mesh whose z coordinates are all 0 is 2D); for a file
/// without cells, the dimension it declares (.node header, Medit "Dimension"), else 2. A file
/// of non-simplex cells gets its dimension here and its InputError from read_mesh.
/// @throws as read_mesh, and InputError for a triangle surface in 3D (z varies). Reads the whole
/// file: O(file size).
TREEMESH_API int mesh_file_dimension(const std::string& path);

}  // namespace treemesh::io
