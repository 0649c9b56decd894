#pragma once
/// @file warp_certificate.h
/// Which warping decisions of stuffing (stuffing.h) on a rank's lattice piece (local_lattice.h)
/// are the serial ones. Stuffing warps in ascending vertex id: vertex v warps onto its nearest
/// alive violating cut, and a cut (v, u) is dead at v's turn when u warped before. So v's
/// decision depends on the decisions of the cut neighbours u with id(u) < id(v) across the cuts
/// that violate v, and theirs on their own, and so on.
///
/// A vertex is *certified* when it is complete (local_lattice.h) and every vertex of its
/// dependency cone is complete: then its cuts, their order and the ids compared are the serial
/// ones, and so is its decision. The cone is over-approximated: a cut (v, u) counts as a
/// dependency of v whenever v is its nearer end (fraction from v <= 1/2, above every alpha of
/// the presets), so the check needs no stuffing parameter and stays sound.

#include <vector>

#include "treemesh/distributed/local_lattice.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::distributed {

/// Per lattice vertex of ll: certified (1) or not (0). Signs by index.side, cut fractions by
/// index.first_crossing, as the mesher's stuffing field computes them.
std::vector<char> certified_vertices(const LocalLattice& ll, const mesh::SurfaceIndex& index,
                                     double alpha_max);

}  // namespace treemesh::distributed
