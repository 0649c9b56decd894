#pragma once
/// @file bcc_lattice.h
/// The graded body-centred cubic lattice of a face+edge balanced octree (Labelle and Shewchuk,
/// "Isosurface Stuffing", SIGGRAPH 2007; docs/mesh3d.md): the tetrahedral mesh that
/// isosurface stuffing later cuts by a surface.
///
/// Vertices: the leaves' corners ("black"), their centres ("red"), and, where the lattice needs
/// them, edge midpoints (an edge with a finer leaf around it) and face centres (a face with a
/// finer leaf across it, or a boundary face whose edges carry midpoints). Tets, per leaf o with
/// centre c and each face s of o:
///
/// | across s                         | tets (per edge e = p1 p2 of s; m = midpoint of e)          |
/// |----------------------------------|------------------------------------------------------------|
/// | a same-size leaf o' (centre c')  | BCC conv(p1, p2, c, c'), or bisected conv(p1, m, c, c'),    |
/// |                                  | conv(m, p2, c, c') when e has a midpoint (emitted once)     |
/// | a larger leaf                    | two half pyramids conv(3 corners of s, c), split along the  |
/// |                                  | diagonal through the larger face's centre                  |
/// | a split node (finer leaves)      | quadrisected conv(p1, m, d, c), conv(m, p2, d, c), d = the  |
/// |                                  | face centre                                               |
/// | the root's boundary              | half pyramids when no edge of s has a midpoint, else the    |
/// |                                  | fan conv(p1, p2, d, c) / conv(p1, m, d, c), conv(m, p2, d, c)|
///
/// Face+edge balance is what makes this conforming: every edge carries at most one midpoint,
/// every face at most one centre, and a face on a larger leaf has no edge midpoints. Every tet
/// has dihedral angles in [45, 120] degrees (BCC: 60 and 90; bisected, quadrisected and fan:
/// 45 to 90; half pyramid: 45 to 120). Tets are positively oriented (det[b-a, c-a, d-a] > 0).

#include <array>
#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::lattice {

/// What a lattice vertex is.
enum class VertexKind : std::uint8_t { corner, centre, edge_midpoint, face_centre };

/// Which template a lattice tet comes from.
enum class TetKind : std::uint8_t { bcc, bisected, half_pyramid, quadrisected, boundary_fan };

struct TREEMESH_API BccLattice {
  std::vector<Vec<3>> vertices;
  std::vector<VertexKind> vertex_kind;           ///< #vertices
  std::vector<std::array<std::uint32_t, 4>> tets;
  std::vector<TetKind> tet_kind;                 ///< #tets
  /// #tets when requested (LatticeParams::tet_cells): the leaf whose centre is a vertex; else
  /// empty (4 bytes per lattice tet that the mesher does not need).
  std::vector<tree::NodeId> tet_cell;
  /// The lattice as a tetrahedral mesh (region 0, no boundary facets listed).
  mesh::TetMesh as_mesh() const;
};

struct LatticeParams {
  bool tet_cells = false;  ///< fill BccLattice::tet_cell
  ProgressFn progress;     ///< optional: stage "lattice", done of total = leaves
};

/// Builds the lattice of `t`. @throws InputError when t is not face+edge balanced (checked
/// locally: a face or edge neighbour more than one level finer), naming the leaf.
/// Complexity: O(#leaves (d + 1)) neighbour queries for a tree of depth d; vertices found by an
/// open-addressing table of integer coordinates (about 2.1 vertices and 13 tets per leaf).
TREEMESH_API BccLattice graded_bcc_lattice(const tree::Octree& t, const LatticeParams& params = {});

}  // namespace treemesh::lattice
