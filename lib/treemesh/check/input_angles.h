#pragma once
/// @file input_angles.h
/// The angles a PSLG forces on any mesh that respects it: at an input vertex, two consecutive
/// segments (in angular order) that enclose a wedge of the domain smaller than a bound force
/// triangle angles at most that wedge next to the vertex (Ruppert 1995; Shewchuk 2002: Delaunay
/// refinement guarantees its bound only away from input angles below 60 degrees). The meshers'
/// quality reports separate the triangles near such wedges from the rest.

#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/pslg.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/pslg/input_domain.h"

namespace treemesh::mesh {

/// A wedge of the domain at an input vertex between two consecutive incident segments.
struct InputWedge {
  std::uint32_t vertex;   ///< input vertex index (0-based)
  double angle;           ///< degrees, in (0, 360)
};

/// The wedges of the domain (by `domain.classify` of a point on the bisector) smaller than
/// `bound_deg` at every input vertex with at least two incident segments. O(S log S + W log V).
TREEMESH_API std::vector<InputWedge> small_input_wedges(const Pslg& pslg, const InputDomain& domain,
                                                        double bound_deg);

/// For each triangle of `m`: 1 when it is near a small wedge, i.e. a corner of it lies within
/// `radius_factor` times the length of the shorter of the wedge's two segments from the
/// wedge's apex (Delaunay refinement puts its concentric shells there), else 0.
/// O(#C x W).
TREEMESH_API std::vector<char> near_small_wedges(const TriMesh& m, const Pslg& pslg,
                                                 const std::vector<InputWedge>& wedges,
                                                 double radius_factor = 1.0);

}  // namespace treemesh::mesh
