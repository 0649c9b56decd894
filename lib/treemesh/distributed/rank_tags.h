#pragma once
/// @file rank_tags.h
/// Boundary markers, group names and regions of the distributed mesh, the serial mesher's
/// (mesh3d.h: mesh::tag_boundary, label_tet_regions) for every P (docs/distributed.md):
///
/// - markers: a boundary facet's tag depends on its three points only (the nearest input
///   triangle to its centroid), so each rank tags its own facets with mesh::tag_boundary;
/// - names: every rank has the surface, so every piece carries its tag_names as marker_names;
/// - regions: face-connected components of the whole mesh, numbered by decreasing volume, ties
///   by the first tet in the serial order. Each rank joins its own tets through their shared
///   faces (union-find); a face of one own tet that is no boundary facet is shared with another
///   rank, and goes, keyed by its three global vertex ids, to the rank the key hashes to, which
///   pairs the two sides; rank 0 joins the ranks' components through those pairs, sums their
///   volumes (6 |tet| per tet, summed per component and rank, then in rank order: the serial sum
///   in another order, so only volumes equal to rounding could be ordered otherwise) and sends
///   each component its region. Components per rank and border faces are the communication.
/// Collective.

#include <mpi.h>

#include <cstddef>

#include "treemesh/distributed/rank_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::distributed {

/// Sets rm.mesh.cell_region to the global regions (above). Returns the number of regions, on
/// every rank.
std::size_t label_regions(MPI_Comm comm, RankMesh& rm);

/// Markers and names (mesh::tag_boundary on the rank's facets), then label_regions. `index` is
/// SurfaceIndex(s). Returns the number of regions.
std::size_t tag_rank_mesh(MPI_Comm comm, RankMesh& rm, const mesh::TriangleSurface& s,
                          const mesh::SurfaceIndex& index);

/// The whole mesh on rank `root` (empty elsewhere): vertices in global id order, cells and
/// boundary facets rank after rank (each rank's in its order: cells in the serial order),
/// regions, markers and names. What `treemesh-mpi --gather` writes: rank root holds the whole
/// mesh. @throws LimitError (on every rank) when the mesh has 2^32 vertices or more.
mesh::TetMesh gather_mesh(MPI_Comm comm, const RankMesh& rm, int root = 0);

}  // namespace treemesh::distributed
