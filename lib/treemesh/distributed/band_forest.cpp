// The band octree as a p4est forest (band_forest.h). Differs from the serial refine_band in
// how it walks (level by level over a partitioned forest instead of depth first), not in what
// it splits: the split decision is mesh::band_split on the same box.
#include "treemesh/distributed/band_forest.h"

#include <p8est.h>
#include <p8est_extended.h>

#include <cmath>
#include <string>

#include "treemesh/core/error.h"

namespace treemesh::distributed {

namespace {

const BandForest& owner(p8est_t* p) { return *static_cast<const BandForest*>(p->user_pointer); }

LeafKey key_of(const p8est_quadrant_t& q) { return {q.x, q.y, q.z, q.level}; }

int refine_fn(p8est_t* p, p4est_topidx_t, p8est_quadrant_t* q) {
  const BandForest& f = owner(p);
  return mesh::band_split(*f.index(), f.params(), f.box(key_of(*q)), 0) != mesh::BandSplit::none;
}

int weight_fn(p8est_t* p, p4est_topidx_t, p8est_quadrant_t* q) {
  return owner(p).weight(key_of(*q));
}

}  // namespace

int leaf_weight(bool centre_inside, bool finest) {
  return 1 + (centre_inside ? 13 : 0) + (finest ? 8 : 0);
}

BandForest::BandForest(MPI_Comm comm, const mesh::SurfaceIndex& index,
                       const mesh::BandRefineParams& p)
    : comm_(comm), index_(&index), params_(p) {
  if (p.depth < 0 || p.depth > kMaxForestDepth)
    throw ParameterError("the distributed mesher needs an octree of depth " +
                         std::to_string(p.depth) + ", more than one p4est tree holds (" +
                         std::to_string(kMaxForestDepth) + "): raise min_size");
  if (!p.refine_points.empty())
    throw ParameterError("the distributed mesher does not take refine_points yet");
  conn_ = p8est_connectivity_new_unitcube();
  forest_ = p8est_new(comm, conn_, 0, nullptr, const_cast<BandForest*>(this));
  // One level per pass, then spread the leaves: recursive refinement would run on rank 0 alone.
  // The rule sees only the quadrant, so the forest is the depth-first serial tree.
  for (;;) {
    const p4est_gloidx_t before = forest_->global_num_quadrants;
    p8est_refine_ext(forest_, 0, p.depth, refine_fn, nullptr, nullptr);
    if (forest_->global_num_quadrants == before) break;
    p8est_partition(forest_, 0, nullptr);
  }
  p8est_balance(forest_, P8EST_CONNECT_EDGE, nullptr);
  p8est_partition(forest_, 0, weight_fn);
}

BandForest::~BandForest() {
  if (forest_) p8est_destroy(forest_);
  if (conn_) p8est_connectivity_destroy(conn_);
}

std::int64_t BandForest::global_leaves() const { return forest_->global_num_quadrants; }
std::int64_t BandForest::local_leaves() const { return forest_->local_num_quadrants; }
std::int64_t BandForest::first_leaf() const {
  return forest_->global_first_quadrant[forest_->mpirank];
}

std::vector<LeafKey> BandForest::leaves() const {
  std::vector<LeafKey> out;
  out.reserve(static_cast<std::size_t>(forest_->local_num_quadrants));
  if (forest_->local_num_quadrants == 0) return out;
  for (p4est_topidx_t t = forest_->first_local_tree; t <= forest_->last_local_tree; ++t) {
    const p8est_tree_t* tree = p8est_tree_array_index(forest_->trees, t);
    for (std::size_t i = 0; i < tree->quadrants.elem_count; ++i)
      out.push_back(
          key_of(*p8est_quadrant_array_index(const_cast<sc_array_t*>(&tree->quadrants), i)));
  }
  return out;
}

Box<3> BandForest::box(const LeafKey& k) const {
  // The serial Octree::cell: lo = origin + coord * side(level), hi = lo + side(level). Both
  // products are exact (side a power of two, coord an integer), so the bits agree.
  const double h = std::ldexp(params_.side, -k.level);
  const int shift = P8EST_MAXLEVEL - k.level;
  const std::int32_t c[3] = {k.x >> shift, k.y >> shift, k.z >> shift};
  Box<3> b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = params_.origin[a] + static_cast<double>(c[a]) * h;
    b.hi[a] = b.lo[a] + h;
  }
  return b;
}

int BandForest::weight(const LeafKey& k) const {
  const Box<3> b = box(k);
  Vec<3> c;
  for (int a = 0; a < 3; ++a) c[a] = 0.5 * (b.lo[a] + b.hi[a]);
  return leaf_weight(index_->side(c) > 0, k.level == params_.depth);
}

std::vector<LeafKey> gather_leaves(const BandForest& f) {
  const std::vector<LeafKey> mine = f.leaves();
  int size = 0;
  MPI_Comm_size(f.comm(), &size);
  const int n = static_cast<int>(mine.size() * 4);
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, f.comm());
  int total = 0;
  for (int r = 0; r < size; ++r) offsets[r] = total, total += counts[r];
  std::vector<LeafKey> all(static_cast<std::size_t>(total / 4));
  MPI_Allgatherv(mine.data(), n, MPI_INT32_T, all.data(), counts.data(), offsets.data(),
                 MPI_INT32_T, f.comm());
  return all;
}

}  // namespace treemesh::distributed
