#pragma once
/// @file quality.h
/// Element quality of simplex meshes, shared by the 2D and 3D meshers, the writers (cell data)
/// and `treemesh quality`. Every measure is computed on the element's shape only, so an inverted
/// (negatively oriented) element has the measures of its mirror image; orientation and
/// degeneracy are decided exactly (CGAL's `orientation_2` / `orientation_3`) and counted apart.
///
/// Measures, per cell, with their value on the equilateral triangle / regular tetrahedron:
///
/// | measure             | triangle (Dim 2)                | tetrahedron (Dim 3)              | ideal      | degenerate |
/// |---------------------|---------------------------------|----------------------------------|------------|------------|
/// | min_angle/max_angle | interior angles, degrees        | dihedral angles, degrees         | 60 / 70.53 | 0 and 180  |
/// | radius_ratio        | 2 r / R                         | 3 r / R                          | 1          | 0          |
/// | aspect_ratio        | l_max / (2 sqrt(3) r)           | l_max / (2 sqrt(6) r)            | 1          | +inf       |
/// | radius_edge_ratio   | R / l_min                       | R / l_min                        | 0.577/0.612| +inf       |
///
/// r is the inradius, R the circumradius, l_min / l_max the shortest / longest edge. The radius
/// ratio lies in [0, 1] (Euler's inequality R >= Dim r); the aspect ratio is Verdict's
/// "aspect ratio" (>= 1); the radius-edge ratio is the one Delaunay refinement bounds (Shewchuk,
/// "What is a good linear finite element?", 2002; Ruppert's and TetGen's `-q` bound), not
/// normalised: 1/sqrt(3) for the equilateral triangle, sqrt(6)/4 for the regular tetrahedron.
/// A degenerate cell (exactly collinear / coplanar corners) gets the "degenerate" column whatever
/// the floating-point arithmetic would give.
///
/// The smallest angle of a triangle is at most 60 degrees; the smallest dihedral angle of a
/// tetrahedron at most arccos(1/3) = 70.53 degrees (`kBestMinAngle`).

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

/// The largest possible smallest angle (degrees): 60 for triangles, arccos(1/3) for tetrahedra.
template <int Dim>
inline constexpr double kBestMinAngle = Dim == 2 ? 60.0 : 70.528779365509308630754;

/// The three interior angles of triangle (a, b, c), degrees, at a, b and c in that order.
/// Computed as atan2(|cross|, dot) per corner, accurate for needles and caps. A zero-length edge
/// gives 0 at both its ends. O(1).
TREEMESH_API std::array<double, 3> triangle_angles(const Vec<2>& a, const Vec<2>& b,
                                                   const Vec<2>& c);

/// The six dihedral angles of tetrahedron (p0, p1, p2, p3), degrees, at the edges in the order
///
///   index:  0       1       2       3       4       5
///   edge:  (0,1)   (0,2)   (0,3)   (1,2)   (1,3)   (2,3)
///
/// The angle at edge (i, j) is pi minus the angle between the normals of the two faces that
/// contain the edge (the faces opposite the other two vertices). Orientation-independent. A face
/// of zero area gives angles that mean nothing: callers use `cell_quality`, which flags it. O(1).
TREEMESH_API std::array<double, 6> dihedral_angles(const Vec<3>& p0, const Vec<3>& p1,
                                                   const Vec<3>& p2, const Vec<3>& p3);

/// The smallest and the largest of dihedral_angles(p0, p1, p2, p3), the same doubles, with the
/// arc tangent taken only where the cosines leave a doubt (usually two of the six). O(1).
TREEMESH_API std::pair<double, double> dihedral_extremes(const Vec<3>& p0, const Vec<3>& p1,
                                                         const Vec<3>& p2, const Vec<3>& p3);

/// Quality measures of one simplex (see the table in the file comment).
struct CellQuality {
  double min_angle = 0;        ///< degrees (triangle: interior; tetrahedron: dihedral)
  double max_angle = 180;      ///< degrees
  double radius_ratio = 0;     ///< Dim r / R in [0, 1]; 1 = equilateral / regular
  double aspect_ratio = std::numeric_limits<double>::infinity();       ///< >= 1; 1 = ideal
  double radius_edge_ratio = std::numeric_limits<double>::infinity();  ///< R / l_min
  double measure = 0;          ///< signed area / volume (floating point; its sign may be wrong
                               ///< for near-degenerate cells: `orientation` is exact)
  int orientation = 0;         ///< exact: +1 positive (counter-clockwise / det > 0), -1, 0
  bool degenerate() const { return orientation == 0; }
};

/// Measures of the simplex with corners `p` (Dim + 1 points, in the cell's vertex order). O(1).
template <int Dim>
TREEMESH_API CellQuality cell_quality(const std::array<Vec<Dim>, Dim + 1>& p);

/// Measures of cell `c` of `m`. @throws InputError when c is out of range, the cell names a
/// vertex that does not exist, or a corner is not finite. O(1).
template <int Dim>
TREEMESH_API CellQuality cell_quality(const SimplexMesh<Dim>& m, std::size_t c);

/// Measures of every cell (#C entries, in cell order). @throws InputError as `cell_quality`.
/// O(#C).
template <int Dim>
TREEMESH_API std::vector<CellQuality> cell_qualities(const SimplexMesh<Dim>& m);

/// Counts of values per bin. With edges e_0 < e_1 < ... < e_n, bin i is [e_i, e_{i+1}) except the
/// last, which is closed: [e_{n-1}, e_n]. Values outside [e_0, e_n] are counted in `below` /
/// `above`, NaN in `nan`; every value is counted exactly once.
struct TREEMESH_API Histogram {
  std::vector<double> edges;         ///< n + 1 strictly increasing bin edges
  std::vector<std::size_t> counts;   ///< n counts
  std::size_t below = 0;             ///< values < e_0
  std::size_t above = 0;             ///< values > e_n
  std::size_t nan = 0;               ///< NaN values
  std::size_t total() const;         ///< sum of counts, below, above and nan
};

/// Histogram of `values` over the bins defined by `edges` (see `Histogram`). O(#values log n).
/// @throws ParameterError when there are fewer than 2 edges, or they are not finite and strictly
/// increasing.
TREEMESH_API Histogram histogram(std::span<const double> values, std::vector<double> edges);

/// Edges 0, w, 2w, ... up to the first multiple of w that is >= hi (at least one bin; the last
/// edge is raised to hi should rounding leave it just below).
/// @throws ParameterError unless w > 0, hi > 0 and both are finite; or when it would take more
/// than 10^6 bins.
TREEMESH_API std::vector<double> uniform_edges(double w, double hi);

/// Parameters of `quality_report`.
struct QualityParams {
  /// Width (degrees) of the bins of the histogram of per-cell smallest angles, which run from 0
  /// up to `kBestMinAngle<Dim>` rounded up to a multiple of the width (5 -> 12 bins in 2D up to
  /// 60, 15 bins in 3D up to 75). Must be in (0, 180].
  double angle_bin_width = 5.0;
};

/// Summary of a mesh's quality. Angles are interior angles in 2D and dihedral angles in 3D.
/// All values are 0 (and `worst_cell` is kNoCell) when the mesh has no cells.
struct QualityReport {
  static constexpr std::size_t kNoCell = std::numeric_limits<std::size_t>::max();

  int dim = 0;                          ///< 2 or 3
  std::size_t vertices = 0;             ///< #V
  std::size_t cells = 0;                ///< #C
  std::size_t degenerate = 0;           ///< cells of zero area / volume (exact)
  std::size_t inverted = 0;             ///< cells of negative orientation (exact)
  double min_angle = 0;                 ///< smallest angle of any cell, degrees
  double max_angle = 0;                 ///< largest angle of any cell, degrees
  double mean_min_angle = 0;            ///< mean over the cells of each cell's smallest angle
  double min_radius_ratio = 0;          ///< smallest radius ratio (0 = degenerate)
  double mean_radius_ratio = 0;         ///< mean radius ratio
  double max_aspect_ratio = 0;          ///< largest aspect ratio (+inf with a degenerate cell)
  double max_radius_edge_ratio = 0;     ///< largest radius-edge ratio (+inf likewise)
  std::size_t worst_cell = kNoCell;     ///< cell with the smallest min_angle (first on ties)
  Histogram min_angle_histogram;        ///< per-cell smallest angles (QualityParams)
};

/// Computes the report for `m`. @throws InputError as `cell_quality`; ParameterError for an
/// angle_bin_width outside (0, 180]. O(#C).
template <int Dim>
TREEMESH_API QualityReport quality_report(const SimplexMesh<Dim>& m,
                                          const QualityParams& params = {});

/// The same report, calling each(c, quality of cell c) for every cell on the way: one pass over
/// the cells for callers that also need the per-cell values (without a vector of them all).
template <int Dim>
TREEMESH_API QualityReport
quality_report(const SimplexMesh<Dim>& m, const QualityParams& params,
               const std::function<void(std::size_t, const CellQuality&)>& each);

}  // namespace treemesh::mesh
