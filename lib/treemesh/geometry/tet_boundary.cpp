// Boundary faces of a tet mesh (tet_boundary.h).
#include "treemesh/geometry/tet_boundary.h"

#include <algorithm>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/parallel.h"

namespace treemesh::mesh {

namespace {
/// Sorts the buckets v0..v1-1 of face uses (bucket v: uses[start[v], start[v + 1]), faces whose
/// smallest vertex is v) by their two larger vertices, ties by use, and sets first[i] where a
/// run of one face starts.
void sort_buckets(const TetMesh& m, const std::vector<std::uint32_t>& start, std::size_t v0,
                  std::size_t v1, std::vector<std::uint32_t>& uses, std::vector<char>& first) {
  struct Use {
    std::uint64_t key;
    std::uint32_t use;
  };
  std::vector<Use> bucket;
  for (std::size_t v = v0; v < v1; ++v) {
    const std::uint32_t b = start[v], e = start[v + 1];
    if (b == e) continue;
    bucket.clear();
    for (std::uint32_t i = b; i < e; ++i) {
      const auto& c = m.cells[uses[i] >> 2];
      const int k = int(uses[i] & 3);
      std::uint32_t x = 0xffffffffu, y = 0;  // the two larger vertices, x < y
      bool skipped_min = false;
      for (int j = 0; j < 4; ++j) {
        if (j == k) continue;
        if (c[j] == v && !skipped_min) {
          skipped_min = true;
          continue;
        }
        x = std::min(x, c[j]);
        y = std::max(y, c[j]);
      }
      bucket.push_back({std::uint64_t(x) << 32 | y, uses[i]});
    }
    std::sort(bucket.begin(), bucket.end(), [](const Use& p, const Use& q) {
      return p.key != q.key ? p.key < q.key : p.use < q.use;
    });
    for (std::size_t i = 0; i < bucket.size(); ++i) {
      uses[b + i] = bucket[i].use;
      first[b + i] = i == 0 || bucket[i].key != bucket[i - 1].key;
    }
  }
}
}  // namespace

void for_each_tet_face(const TetMesh& m,
                       const std::function<void(const std::uint32_t* uses, std::size_t n)>& f,
                       const std::vector<char>* skip) {
  const std::size_t nc = m.cells.size();
  if (nc >= (std::size_t{1} << 30)) throw Error("for_each_tet_face: too many tets");
  // Buckets for every id the cells use (a mesh whose vertex list is not filled in yet works).
  std::size_t nv = m.vertices.size();
  for (const auto& c : m.cells)
    for (auto v : c) nv = std::max<std::size_t>(nv, std::size_t(v) + 1);
  constexpr std::uint32_t kSkip = 0xffffffffu;
  // The face's smallest vertex, or kSkip for a face left out.
  auto smallest = [skip](const TetMesh::Cell& c, int k) {
    std::uint32_t s = 0xffffffffu;
    bool all = skip != nullptr;
    for (int i = 0; i < 4; ++i)
      if (i != k) s = std::min(s, c[i]), all = all && (*skip)[c[i]];
    return all ? kSkip : s;
  };
  // Counting sort of the face uses by their smallest vertex.
  std::vector<std::uint32_t> start(nv + 2, 0);
  for (const auto& c : m.cells)
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t s = smallest(c, k);
      if (s != kSkip) ++start[s + 2];
    }
  for (std::size_t v = 2; v < start.size(); ++v) start[v] += start[v - 1];
  std::vector<std::uint32_t> uses(start.back());
  for (std::uint32_t t = 0; t < nc; ++t)
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t s = smallest(m.cells[t], k);
      if (s != kSkip) uses[start[s + 1]++] = 4 * t + k;
    }
  // Now bucket v is uses[start[v], start[v + 1]); sort it by the other two vertices (buckets
  // in parallel: a total order, ties by use, so the same result for every thread count) and
  // mark where each run of one key (a face) starts.
  std::vector<char> first(uses.size(), 0);
  parallel::for_chunks(nv, 4096, [&](std::size_t v0, std::size_t v1) {
    sort_buckets(m, start, v0, v1, uses, first);
  });
  // The faces in order (bucket by bucket), on this thread.
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && !first[j]) ++j;
    f(&uses[i], j - i);
    i = j;
  }
}

void compute_tet_boundary(TetMesh& m) { compute_tet_boundary(m, nullptr); }

void compute_tet_boundary(TetMesh& m, const std::vector<char>* inner) {
  std::vector<std::array<std::uint32_t, 3>> boundary;
  for_each_tet_face(
      m,
      [&](const std::uint32_t* uses, std::size_t n) {
        if (n == 1) boundary.push_back(tet_face(m.cells[uses[0] >> 2], int(uses[0] & 3)));
      },
      inner);
  m.boundary = std::move(boundary);
  m.boundary_marker.assign(m.boundary.size(), 0);
}

}  // namespace treemesh::mesh
