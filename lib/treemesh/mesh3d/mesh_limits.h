#pragma once
/// @file mesh_limits.h
/// Resource limits of the 3D mesher: the number of output tets and the peak memory of the whole
/// run. The mesher estimates both from the balanced octree, before the lattice (its biggest
/// array) is built, and refuses with a LimitError that names the limit and the estimate instead
/// of running out of memory; the band refinement stops as soon as its leaves alone would exceed
/// the memory limit, so a tiny min_size cannot run for minutes first.
///
/// The estimate (docs/reliability.md has the measurements behind its constants):
///   lattice tets  = kLatticeTetsPerLeaf * leaves  (12.6-12.8 measured on the corpus),
///   output tets   = lattice tets * the fraction of sampled leaves whose centre is inside,
///   peak memory   = kBaseBytes + kBytesPerInputTriangle * input triangles
///                   + max(kBytesPerLatticeTet * lattice tets, kBytesPerTet * output tets),
/// the first term of the max being the stuffing's peak (lattice and mesh together), the second
/// the checks, quality and writers after it.

#include <cstddef>
#include <string>

#include "treemesh/core/export.h"
#include "treemesh/surface/surface_index.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::mesh {

inline constexpr double kLatticeTetsPerLeaf = 12.8;
inline constexpr double kBytesPerLatticeTet = 56;
inline constexpr double kBytesPerTet = 115;
inline constexpr double kBytesPerInputTriangle = 560;
inline constexpr double kBaseBytes = 32e6;
/// The early refusal of max_tets waits for the estimate to pass the limit by this factor (the
/// real count is checked after stuffing).
inline constexpr double kTetEstimateSlack = 1.1;
/// The default memory limit: this fraction of the machine's physical memory.
inline constexpr double kDefaultMemoryFraction = 0.8;

struct MeshLimits {
  /// Largest number of output tets; 0: no limit.
  std::size_t max_tets = 0;
  /// Largest estimated peak memory of the run, bytes. 0: kDefaultMemoryFraction of the
  /// machine's physical memory; SIZE_MAX: no limit.
  std::size_t max_memory = 0;
};

/// The limit max_memory stands for (0 resolved to the default; SIZE_MAX when there is none).
TREEMESH_API std::size_t memory_limit(const MeshLimits& limits);

struct MeshEstimate {
  std::size_t leaves = 0;
  double lattice_tets = 0, tets = 0, peak_bytes = 0;
};

/// Estimates the mesh from the balanced band octree (leaf centres sampled at a stride of at most
/// 4096 samples, `side` > 0 counting as inside). O(leaves + 4096 log T).
TREEMESH_API MeshEstimate estimate_mesh(const tree::Octree& t, const SurfaceIndex& index,
                                        std::size_t input_triangles);

/// The leaf count at which the band refinement stops: its lattice alone would exceed the memory
/// limit (SIZE_MAX when there is none).
TREEMESH_API std::size_t refinement_leaf_cap(const MeshLimits& limits, std::size_t input_triangles);

/// @throws LimitError naming max_tets or max_memory, the estimate and the limit, when the
/// estimate exceeds max_memory or kTetEstimateSlack * max_tets. `stage` says when it was made
/// ("after balancing the octree").
TREEMESH_API void enforce_limits(const MeshEstimate& e, const MeshLimits& limits,
                                 const std::string& stage);

/// @throws LimitError when the finished mesh has more than max_tets tets.
TREEMESH_API void enforce_tet_limit(std::size_t tets, const MeshLimits& limits);

}  // namespace treemesh::mesh
