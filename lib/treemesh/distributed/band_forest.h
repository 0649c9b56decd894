#pragma once
/// @file band_forest.h
/// The serial mesher's octree as a distributed p4est forest (docs/distributed.md): one p8est
/// tree = the serial root cube (mesh3d/band_refine.h: band_root), refined by the serial band rule
/// (band_split) to the same finest level, 2:1 balanced across faces and edges (p8est_balance
/// with P8EST_CONNECT_EDGE = the serial BalanceKind::face_edge), and partitioned along the
/// Morton curve by the expected work per leaf (leaf_weight).
///
/// Coordinates: p4est's, at P8EST_MAXLEVEL = 19 resolution; a leaf of level l at (x, y, z) is
/// the serial cell of level l at integer position x >> (19 - l), and the global leaf order (rank
/// after rank, each in Morton order) is the serial for_each_leaf order (child slot x + 2y + 4z
/// in both). One tree holds octants to level 18 (P8EST_QMAXLEVEL), so depth <= 18 (the lattice
/// needs leaf centres at level depth + 1 <= 19).
///
/// Every rank passes the same surface index and parameters; every call is collective.

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "treemesh/core/vec.h"
#include "treemesh/mesh3d/band_refine.h"
#include "treemesh/surface/surface_index.h"

struct p8est;
struct p8est_connectivity;

namespace treemesh::distributed {

/// The deepest band octree one p8est tree holds (octant levels <= 18).
inline constexpr int kMaxForestDepth = 18;

/// A leaf in p4est coordinates (units of the root side / 2^19).
struct LeafKey {
  std::int32_t x = 0, y = 0, z = 0;
  std::int32_t level = 0;
  friend bool operator==(const LeafKey&, const LeafKey&) = default;
};

/// The partition weight of a leaf: its expected share of the run time, in units of one
/// outside leaf's (signs of its lattice vertices). A leaf whose centre is inside the surface
/// adds its ~13 lattice tets (bcc_lattice.h) that become output tets; a finest leaf (the band)
/// adds the cut, warping and stencil work. Weights are >= 1 and <= 1 + 13 + 8.
int leaf_weight(bool centre_inside, bool finest);

class BandForest {
 public:
  /// Builds the forest: refinement one level per pass, each pass followed by a uniform
  /// partition (p8est_new leaves all but rank 0 empty), then balance and the weighted partition.
  /// p.refine_points must be empty (not supported yet); p.progress and p.max_leaves are unused.
  /// @throws ParameterError when p.depth > kMaxForestDepth or refine_points are given (on every
  /// rank alike: the parameters are the same everywhere).
  BandForest(MPI_Comm comm, const mesh::SurfaceIndex& index, const mesh::BandRefineParams& p);
  ~BandForest();
  BandForest(const BandForest&) = delete;
  BandForest& operator=(const BandForest&) = delete;

  /// The p4est forest (owned).
  p8est* forest() const { return forest_; }
  MPI_Comm comm() const { return comm_; }
  const mesh::BandRefineParams& params() const { return params_; }
  const mesh::SurfaceIndex* index() const { return index_; }
  std::int64_t global_leaves() const;
  /// This rank's first leaf in the global order, and its number of leaves.
  std::int64_t first_leaf() const;
  std::int64_t local_leaves() const;
  /// This rank's leaves in order.
  std::vector<LeafKey> leaves() const;
  /// The box of a leaf in model coordinates: the serial Octree::cell of the same cell, bit for bit.
  Box<3> box(const LeafKey& k) const;
  /// The partition weight of a leaf (leaf_weight of its centre's side and level).
  int weight(const LeafKey& k) const;

 private:
  MPI_Comm comm_;
  const mesh::SurfaceIndex* index_;
  mesh::BandRefineParams params_;
  p8est_connectivity* conn_ = nullptr;
  p8est* forest_ = nullptr;
};

/// All leaves of the forest on every rank, in the global order (for tests and small runs:
/// O(global leaves) memory per rank). Collective.
std::vector<LeafKey> gather_leaves(const BandForest& f);

}  // namespace treemesh::distributed
