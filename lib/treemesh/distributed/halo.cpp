// Layers of ghost leaves (halo.h): p4est's ghost layer, expanded one layer at a time; a leaf's
// layer is the expansion that brought it in.
#include "treemesh/distributed/halo.h"

#include <p8est.h>
#include <p8est_ghost.h>

#include <algorithm>
#include <unordered_set>

namespace treemesh::distributed {

std::vector<HaloLeaf> build_halo(const BandForest& f, int layers) {
  p8est_t* p = f.forest();
  p8est_ghost_t* g = p8est_ghost_new(p, P8EST_CONNECT_FULL);
  std::vector<HaloLeaf> out;
  std::unordered_set<std::int64_t> seen;
  for (int layer = 1; layer <= layers; ++layer) {
    if (layer > 1) p8est_ghost_expand(p, g);
    for (int r = 0; r < g->mpisize; ++r)
      for (p4est_locidx_t i = g->proc_offsets[r]; i < g->proc_offsets[r + 1]; ++i) {
        const auto* q = p8est_quadrant_array_index(&g->ghosts, static_cast<std::size_t>(i));
        const std::int64_t gi = p->global_first_quadrant[r] + q->p.piggy3.local_num;
        if (!seen.insert(gi).second) continue;
        out.push_back({{q->x, q->y, q->z, q->level}, gi, r, layer});
      }
  }
  p8est_ghost_destroy(g);
  std::sort(out.begin(), out.end(),
            [](const HaloLeaf& a, const HaloLeaf& b) { return a.global_index < b.global_index; });
  return out;
}

}  // namespace treemesh::distributed
