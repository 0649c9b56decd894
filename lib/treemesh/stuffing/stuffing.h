#pragma once
/// @file stuffing.h
/// Isosurface stuffing (Labelle and Shewchuk, SIGGRAPH 2007) on the graded BCC lattice, as
/// docs/mesh3d.md ("Stuffing") describes it: signs at lattice vertices, cut points on lattice
/// edges whose ends have strictly opposite signs, warping of violated vertices onto cut points
/// (any order, ascending vertex id), then one of the paper's stencils per BCC tet, with the
/// quad diagonal rules A (truncated long edge) and B (the parity rule, in integers).
///
///   lattice (bcc_lattice.h) + field f (> 0 inside) -> signs -> cut points -> warp -> stencils
///
/// Lattice coordinates: every lattice vertex is L = (p - origin) / unit with integer L, unit =
/// half the side of the finest leaf (black = all even, red = all odd on the finest grid). The
/// surface must cross only BCC tets (the finest, uniform part of the lattice): a graded tet with
/// vertices of both signs is an InputError naming its place, unless StuffingParams::
/// graded_surface allows it (local refinement, docs/mesh3d.md "Local refinement"): then graded
/// tets and coarser BCC tets are cut too, with no proven angle bound for their tets, and a warp
/// that would invert a tet is undone. Default preset: alpha_long = 0.24999,
/// alpha_short = 0.41189 ("minimum dihedral, safe"), guaranteed dihedral range [9.3171, 161.6432]
/// degrees; quadruple-zero tets (all four vertices on the surface) are discarded.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/lattice/bcc_lattice.h"

namespace treemesh::stuffing {

/// The dihedral rows of the paper's Table 1 (docs/mesh3d.md, "Stuffing") that need no ordered warping.
struct Preset {
  const char* name;
  double alpha_long, alpha_short;
  double min_dihedral, max_dihedral;  ///< guaranteed range, degrees
  bool safe;                          ///< no BCC tet can invert by warping
};
inline constexpr Preset kMinDihedralSafe{"min_dihedral_safe", 0.24999, 0.41189, 9.3171, 161.6432, true};
inline constexpr Preset kMaxDihedralSafe{"max_dihedral_safe", 0.24999, 0.40173, 9.0551, 160.5331, true};
inline constexpr Preset kMinDihedralUnsafe{"min_dihedral_unsafe", 0.28511, 0.39882, 10.7843, 164.7373, false};
inline constexpr Preset kMaxDihedralUnsafe{"max_dihedral_unsafe", 0.26649, 0.36918, 8.9716, 158.7403, false};

/// The implicit description of the domain.
struct Field {
  /// f(p): > 0 inside, < 0 outside, 0 on the surface. Must be finite at every lattice vertex.
  /// Both functions are called from several threads at once (stuff() runs them in parallel in
  /// the caller's TBB arena, core/parallel.h): they must be safe to call concurrently.
  std::function<double(const Vec<3>&)> value;
  /// Optional: the cut fraction t in (0, 1) from the inside point `in` to the outside point
  /// `out` (the surface crossing). Default: bisection of `value` to 2^-40 of the edge.
  std::function<double(const Vec<3>& in, const Vec<3>& out)> cut;
};

struct StuffingParams {
  Preset preset = kMinDihedralSafe;
  /// Let the surface cross graded tets and BCC tets of any level (an octree refined further
  /// near thin parts). Their stencils follow the same quad-diagonal rules where the face has a
  /// BCC face's edges (so faces shared with BCC tets agree), else the diagonal from the smaller
  /// vertex id; a prism whose three diagonals turn in a cycle gets a Steiner vertex at its
  /// centroid (8 tets). A warp that leaves an output tet of non-positive volume is refused and
  /// the stencils rerun (at most 8 rounds). The preset's proven range holds only for the tets
  /// of finest BCC tets away from the refined parts.
  bool graded_surface = false;
  /// Optional: stage "stuffing", done of total = #vertices (signs) + 2 #tets (cuts, stencils),
  /// called from the calling thread only.
  ProgressFn progress;
};

struct StuffingStats {
  std::size_t lattice_vertices = 0, lattice_tets = 0;
  std::size_t inside = 0, outside = 0, zero = 0;  ///< vertex signs before warping
  std::size_t cut_points = 0, warped = 0;
  std::size_t kept_whole = 0, stencil_tets = 0, quadruple_zero_discarded = 0;
  std::size_t inverted_bcc = 0;  ///< unsafe presets: BCC tets of non-positive volume after warping
  // graded_surface only:
  std::size_t graded_cut_tets = 0;  ///< lattice tets not finest BCC that the surface crosses
  std::size_t steiner_points = 0;   ///< prisms split at a centroid
  std::size_t warps_refused = 0;    ///< vertices whose warp would have inverted a tet
  int warp_rounds = 0;              ///< stencil passes (1 when no warp was refused)
};

/// Stuffs the lattice of an octree. `unit` = half the finest leaf side, `origin` = the root's
/// lower corner. Returns the inside mesh (region 0) with its boundary faces (marker 0).
/// cell_lattice_tet (optional): per output cell, the lattice tet whose stencil made it (the
/// distributed mesher keeps the cells of its own leaves' lattice tets).
/// graded_vertex (optional, graded_surface): per output vertex, 1 where the preset's proof does
/// not reach: a Steiner vertex, a cut point on an edge with an end at a graded lattice tet, or
/// such an end itself when it was warped or is an end of a cut edge. Tets without such a
/// vertex come from BCC tets in a uniform neighbourhood and keep the proven range.
/// @throws InputError for a non-finite field value (naming the point) or a surface that crosses
/// a graded tet (without graded_surface); Error if an internal post-condition fails (a bug), or
/// with graded_surface when refusing warps cannot make every tet positive (naming its place).
TREEMESH_API mesh::TetMesh stuff(const lattice::BccLattice& lattice, const Vec<3>& origin,
                                 double unit, const Field& field, const StuffingParams& params = {},
                                 StuffingStats* stats = nullptr,
                                 std::vector<std::uint32_t>* cell_lattice_tet = nullptr,
                                 std::vector<char>* graded_vertex = nullptr);

}  // namespace treemesh::stuffing
