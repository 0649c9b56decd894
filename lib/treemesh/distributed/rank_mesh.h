#pragma once
/// @file rank_mesh.h
/// A rank's part of the distributed mesh (docs/distributed.md): the stuffed tets of its own
/// leaves, made by the serial stuffing (stuffing.h) on its lattice piece (local_lattice.h), with
/// one global id per vertex.
///
///   halo of L layers (whole up to full_layers, beyond only the band) -> lattice piece ->
///   certificate (warp_certificate.h): every vertex of an own tet must be *solid* (each lattice tet
///   around it exact with certified vertices), else all ranks retry with L + 1 -> stuffing -> the
///   cells of own lattice tets -> vertex owners and global ids.
///
/// Vertex owner: the lowest rank among the leaves whose stuffed cells contain the vertex (each
/// rank that has the vertex sees all those cells exactly, since the vertex is solid there, so all
/// agree without communication). Global ids: the owners number their vertices in their own order
/// of first use, rank after rank (an exclusive scan of the counts); the others ask the owner by
/// coordinates (the same bits on every rank: the same expressions on the same inputs). The ids
/// depend on P; the coordinates and tets do not: their union over the ranks is the serial mesh.
/// Collective.

#include <cstdint>
#include <vector>

#include "treemesh/distributed/band_forest.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/stuffing/stuffing.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::distributed {

struct RankMeshParams {
  stuffing::StuffingParams stuffing;
  int first_layers = 5;  ///< halo layers of the first try (what the torus needs on 2 and 3 ranks)
  int max_layers = 10;   ///< the last try; beyond, an Error
  /// Halo layers taken whole; beyond, only the finest leaves (local_lattice.h), but in the last
  /// two tries.
  int full_layers = 3;
};

struct RankMesh {
  /// Own cells (region 0 until label_regions, rank_tags.h), the vertices they use, and the
  /// boundary facets of the own cells (outward, marker 0 until tag_rank_mesh).
  mesh::TetMesh mesh;
  std::vector<std::int64_t> global_id;  ///< per vertex
  std::vector<char> owned;              ///< per vertex: this rank numbers it
  std::int64_t global_vertices = 0;     ///< over all ranks
  std::int64_t global_cells = 0;
  int halo_layers = 0;  ///< the halo depth that certified every own tet
  std::size_t lattice_vertices = 0, lattice_tets = 0;  ///< of the local piece (halo included)
  /// lattice_s: all tries (halo_s + piece_s + certify_s, each summed over the tries).
  double lattice_s = 0, stuffing_s = 0, numbering_s = 0;
  double halo_s = 0, piece_s = 0, certify_s = 0;
  int tries = 0;
};

/// @throws Error when no halo depth up to max_layers certifies the own tets (on every rank).
RankMesh mesh_rank(const BandForest& f, const mesh::SurfaceIndex& index,
                   const RankMeshParams& params = {});

}  // namespace treemesh::distributed
