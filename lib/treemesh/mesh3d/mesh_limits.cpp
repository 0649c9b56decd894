// Resource limits of the 3D mesher (mesh_limits.h).
#include "treemesh/mesh3d/mesh_limits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/machine.h"

namespace treemesh::mesh {

namespace {
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
constexpr std::size_t kSamples = 4096;

double base_bytes(std::size_t input_triangles) {
  return kBaseBytes + kBytesPerInputTriangle * double(input_triangles);
}

std::string megabytes(double bytes) { return number_string(std::round(bytes / 1e6)) + " MB"; }
}  // namespace

std::size_t memory_limit(const MeshLimits& limits) {
  if (limits.max_memory != 0) return limits.max_memory;
  const std::size_t phys = physical_memory_bytes();
  return phys == 0 ? kNone : static_cast<std::size_t>(kDefaultMemoryFraction * double(phys));
}

MeshEstimate estimate_mesh(const tree::Octree& t, const SurfaceIndex& index,
                           std::size_t input_triangles) {
  MeshEstimate e;
  e.leaves = t.leaf_count();
  const std::size_t stride = std::max<std::size_t>(1, e.leaves / kSamples);
  std::size_t k = 0, sampled = 0, inside = 0;
  t.for_each_leaf([&](tree::NodeId n) {
    if (k++ % stride != 0) return;
    const Box<3> b = t.cell(n);
    Vec<3> c;
    for (int a = 0; a < 3; ++a) c[a] = 0.5 * (b.lo[a] + b.hi[a]);
    ++sampled;
    if (index.side(c) > 0) ++inside;
  });
  e.lattice_tets = kLatticeTetsPerLeaf * double(e.leaves);
  e.tets = sampled == 0 ? 0 : e.lattice_tets * double(inside) / double(sampled);
  e.peak_bytes = base_bytes(input_triangles) +
                 std::max(kBytesPerLatticeTet * e.lattice_tets, kBytesPerTet * e.tets);
  return e;
}

std::size_t refinement_leaf_cap(const MeshLimits& limits, std::size_t input_triangles) {
  const std::size_t mem = memory_limit(limits);
  if (mem == kNone) return kNone;
  const double room = std::max(0.0, double(mem) - base_bytes(input_triangles));
  return static_cast<std::size_t>(room / (kBytesPerLatticeTet * kLatticeTetsPerLeaf)) + 1;
}

void enforce_limits(const MeshEstimate& e, const MeshLimits& limits, const std::string& stage) {
  // The estimate is within a few percent of the count on the corpus; a mesh estimated just
  // above the limit may come out below it, so the early refusal waits for kTetEstimateSlack and
  // enforce_tet_limit has the last word on the real count.
  if (limits.max_tets != 0 && e.tets > kTetEstimateSlack * double(limits.max_tets))
    throw LimitError("the mesh would have about " + number_string(std::round(e.tets)) +
                     " tets (estimated " + stage + " from " + std::to_string(e.leaves) +
                     " leaves), more than max_tets = " + std::to_string(limits.max_tets) +
                     "; raise min_size or max_tets");
  const std::size_t mem = memory_limit(limits);
  if (mem != kNone && e.peak_bytes > double(mem))
    throw LimitError("the run would need about " + megabytes(e.peak_bytes) +
                     " of memory (estimated " + stage + " from " + std::to_string(e.leaves) +
                     " leaves, about " + number_string(std::round(e.tets)) +
                     " tets), more than max_memory = " + megabytes(double(mem)) +
                     "; raise min_size or max_memory");
}

void enforce_tet_limit(std::size_t tets, const MeshLimits& limits) {
  if (limits.max_tets != 0 && tets > limits.max_tets)
    throw LimitError("the mesh has " + std::to_string(tets) + " tets, more than max_tets = " +
                     std::to_string(limits.max_tets) + "; raise min_size or max_tets");
}

}  // namespace treemesh::mesh
