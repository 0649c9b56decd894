#pragma once
/// @file halo.h
/// The leaves of other ranks around this rank's own, in layers (docs/distributed.md): layer 1 is
/// p4est's ghost layer across faces, edges and corners (p8est_ghost_new, P8EST_CONNECT_FULL),
/// layer k + 1 what p8est_ghost_expand adds to layer k. Each leaf with its global index (its place
/// in the global leaf order, which is the serial for_each_leaf order) and owner rank.
/// Collective.

#include <cstdint>
#include <vector>

#include "treemesh/distributed/band_forest.h"

namespace treemesh::distributed {

struct HaloLeaf {
  LeafKey key;
  std::int64_t global_index = 0;
  int owner = 0;
  int layer = 0;  ///< 1 .. layers
};

/// The halo of `layers` >= 1 layers, ordered by global index.
std::vector<HaloLeaf> build_halo(const BandForest& f, int layers);

}  // namespace treemesh::distributed
