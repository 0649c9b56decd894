#pragma once
/// @file local_lattice.h
/// A rank's piece of the graded BCC lattice, built by the serial lattice code
/// (lattice/bcc_lattice.h) on a serial octree of its own leaves, its halo (halo.h) and coarse
/// fill cells elsewhere (docs/distributed.md, "Per rank"):
///
///   - the octree: the root cube split down to every own and halo leaf, then face+edge balanced
///     (tree/balance.h). Balance never splits a true leaf: the global tree is a balanced
///     refinement of this one, and balance gives the coarsest;
///   - a leaf's tets depend only on the leaves touching it, so the tets of every true leaf that
///     touches no fill cell (an *exact* leaf; found by a box search from each fill cell) are the
///     serial tets, in the serial order within the leaf;
///   - the halo is taken whole up to full_layers, beyond it only its finest leaves (the band,
///     where the warping dependencies of warp_certificate.h run): the coarse leaves of the deeper
///     layers would cover far more volume (each layer of a graded region doubles the cell side);
///   - only the exact tets are kept, by (global leaf index, place in the leaf), which is the serial
///     order; vertices renumbered by first use in that order. So for every
///     vertex all of whose tets are exact (a *complete* vertex), comparing ids compares serial ids,
///     which is what stuffing's warping order needs.

#include <cstdint>
#include <vector>

#include "treemesh/distributed/band_forest.h"
#include "treemesh/distributed/halo.h"
#include "treemesh/lattice/bcc_lattice.h"

namespace treemesh::distributed {

struct LocalLattice {
  lattice::BccLattice lattice;         ///< the exact tets in serial order (no tet_cell)
  std::vector<std::int64_t> tet_leaf;  ///< per tet: global index of its leaf
  std::vector<int> tet_rank;           ///< per tet: owner rank of its leaf
  std::vector<int> tet_layer;          ///< per tet: 0 own leaf, else its halo layer
  std::vector<char> vertex_complete;   ///< per vertex: every tet around it is exact (kept)
};

/// halo: from build_halo (any number of layers); full_layers: the layers taken whole.
LocalLattice build_local_lattice(const BandForest& f, const std::vector<HaloLeaf>& halo,
                                 int full_layers);

}  // namespace treemesh::distributed
