#pragma once
/// @file boundary_choice.h
/// The boundary mode a surface gets when none is asked for: the default of `treemesh mesh` and
/// of the Python package (docs/mesh3d.md, "Exact boundaries: which boundary by default").
///
/// Exact when the input asks for features: borders between boundary groups, or feature edges
/// listed by the user. Otherwise exact when the surface has feature curves (creases at the
/// feature angle) spaced like a designed part's, and smooth when they are spaced like a scan's.
/// Measured at the default cell (the first finest side, before any halving), corners per cell
/// of crease length: 0 to 0.172 on the corpus's designed parts (pipe, rotor and turbine 0,
/// couplingdown 0.012, double-torus 0.013, anchor 0.024, joint 0.025, the cube 0.026, step
/// 0.028, star 0.034, fandisk 0.059, knot2 0.083, casting 0.172); 0.875 to 10.2 on its scans,
/// where the 30-degree test finds noise (bunny 0.875, fertility 1.08, elephant 1.34,
/// decimated-max 1.49, screwdriver 3.59, armadillo 4.15; bunny00, whose nine crease edges are a
/// tenth of a cell each, 10.2). On scans the exact mode costs the proven range and several
/// times the time, and the "features" it keeps are noise.

#include <cstddef>
#include <string>

#include "treemesh/core/export.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_features.h"

namespace treemesh::mesh {

/// At most this many corners per cell of feature-curve length: exact by default.
inline constexpr double kExactDefaultCornersPerCell = 0.25;

struct BoundaryChoice {
  BoundaryMode mode = BoundaryMode::smooth;
  std::size_t group_border_edges = 0;
  std::size_t feature_curves = 0, feature_corners = 0;  ///< at the feature angle (no groups)
  double feature_length_cells = 0;                      ///< the feature edges' total length / cell
  double corners_per_cell = 0;  ///< feature_corners / feature_length_cells (0 without)
  /// Why, for a summary: e.g. "3 edges between boundary groups", "feature curves with a corner
  /// every 17.8 cells", "creases with a corner every 1.1 cells, as on scans".
  std::string reason;
};

/// The default boundary of closed surface s (check_closed_surface first) meshed at finest side
/// `cell` > 0, with the feature angle and user edges of `features`. Costs a surface index and
/// feature detection when s has no group borders and no user edges.
/// @throws ParameterError for cell <= 0 or bad feature parameters.
TREEMESH_API BoundaryChoice default_boundary(const TriangleSurface& s,
                                             const FeatureParams& features, double cell);

/// The finest side a surface is meshed at with min_size (<= 0: the default, the larger
/// bounding-box extent / kDefaultCellsAcross) before any halving or refinement.
TREEMESH_API double first_finest_side(const TriangleSurface& s, double min_size);

}  // namespace treemesh::mesh
