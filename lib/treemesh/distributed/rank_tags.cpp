// Markers, names, regions and the gathered mesh of the distributed mesher (rank_tags.h).
#include "treemesh/distributed/rank_tags.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/geometry/tet_boundary.h"
#include "treemesh/mesh3d/mesh3d.h"

namespace treemesh::distributed {

namespace {

template <class T>
MPI_Datatype mpi_type();
template <>
MPI_Datatype mpi_type<std::int64_t>() {
  return MPI_INT64_T;
}
template <>
MPI_Datatype mpi_type<double>() {
  return MPI_DOUBLE;
}
template <>
MPI_Datatype mpi_type<int>() {
  return MPI_INT;
}

/// Every rank's `mine`, concatenated in rank order, on `root` (empty elsewhere). The total must
/// fit MPI's int counts: a LimitError on every rank otherwise (all know the counts).
template <class T>
std::vector<T> gatherv(MPI_Comm comm, const std::vector<T>& mine, int root) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const std::int64_t n = static_cast<std::int64_t>(mine.size());
  std::vector<std::int64_t> counts(static_cast<std::size_t>(size));
  MPI_Allgather(&n, 1, MPI_INT64_T, counts.data(), 1, MPI_INT64_T, comm);
  const std::int64_t total = std::accumulate(counts.begin(), counts.end(), std::int64_t{0});
  if (total > INT_MAX)
    throw LimitError("gathering " + std::to_string(total) +
                     " values on one rank exceeds MPI's int counts (a limit of this version)");
  std::vector<int> c(counts.begin(), counts.end()), off(static_cast<std::size_t>(size), 0);
  for (int r = 1; r < size; ++r) off[r] = off[r - 1] + c[r - 1];
  std::vector<T> all(rank == root ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(mine.data(), static_cast<int>(n), mpi_type<T>(), all.data(), c.data(), off.data(),
              mpi_type<T>(), root, comm);
  return all;
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}
/// Joins the sets of a and b; the root is the smaller index.
void join(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  a = find(parent, a), b = find(parent, b);
  if (a < b)
    parent[b] = a;
  else
    parent[a] = b;
}

using Face = std::array<std::uint32_t, 3>;
Face sorted(Face f) {
  std::sort(f.begin(), f.end());
  return f;
}

}  // namespace

std::size_t label_regions(MPI_Comm comm, RankMesh& rm) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  mesh::TetMesh& m = rm.mesh;
  const std::size_t n = m.cells.size();
  // Own tets joined through their shared faces; faces of one own tet that are no boundary facet
  // lie on a rank border.
  std::vector<Face> boundary;
  boundary.reserve(m.boundary.size());
  for (const auto& b : m.boundary) boundary.push_back(sorted(b));
  std::sort(boundary.begin(), boundary.end());
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<std::pair<std::array<std::int64_t, 3>, std::uint32_t>> border;  // (gids, tet)
  mesh::for_each_tet_face(m, [&](const std::uint32_t* uses, std::size_t k) {
    for (std::size_t i = 1; i < k; ++i) join(parent, uses[0] >> 2, uses[i] >> 2);
    if (k != 1) return;
    const Face f = sorted(mesh::tet_face(m.cells[uses[0] >> 2], static_cast<int>(uses[0] & 3)));
    if (std::binary_search(boundary.begin(), boundary.end(), f)) return;
    std::array<std::int64_t, 3> g{rm.global_id[f[0]], rm.global_id[f[1]], rm.global_id[f[2]]};
    std::sort(g.begin(), g.end());
    border.push_back({g, uses[0] >> 2});
  });
  // Local components, numbered by their first tet; volumes in tet order (as the serial sum).
  std::vector<std::int64_t> comp_of(n, -1);
  std::vector<double> volume;
  for (std::uint32_t t = 0; t < n; ++t)
    if (find(parent, t) == t) {
      comp_of[t] = static_cast<std::int64_t>(volume.size());
      volume.push_back(0);
    }
  for (std::uint32_t t = 0; t < n; ++t)
    volume[comp_of[find(parent, t)]] += mesh::volume6(m, m.cells[t]);

  // Border faces to the rank their key hashes to: (g0, g1, g2, component).
  std::vector<std::vector<std::int64_t>> out(static_cast<std::size_t>(size));
  for (const auto& [g, t] : border) {
    const std::uint64_t h = static_cast<std::uint64_t>(g[0]) * 0x9E3779B97F4A7C15ull ^
                            static_cast<std::uint64_t>(g[1]) * 0xC2B2AE3D27D4EB4Full ^
                            static_cast<std::uint64_t>(g[2]);
    auto& o = out[static_cast<std::size_t>(h % static_cast<std::uint64_t>(size))];
    o.insert(o.end(), {g[0], g[1], g[2], comp_of[find(parent, t)]});
  }
  std::vector<int> send_n(size), recv_n(size), send_off(size, 0), recv_off(size, 0);
  for (int r = 0; r < size; ++r) send_n[r] = static_cast<int>(out[r].size());
  MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm);
  for (int r = 1; r < size; ++r)
    send_off[r] = send_off[r - 1] + send_n[r - 1], recv_off[r] = recv_off[r - 1] + recv_n[r - 1];
  std::vector<std::int64_t> send,
      recv(static_cast<std::size_t>(recv_off[size - 1] + recv_n[size - 1]));
  for (const auto& o : out) send.insert(send.end(), o.begin(), o.end());
  MPI_Alltoallv(send.data(), send_n.data(), send_off.data(), MPI_INT64_T, recv.data(),
                recv_n.data(), recv_off.data(), MPI_INT64_T, comm);
  // Pair the two sides of each face: (rank a, component a, rank b, component b).
  struct Side {
    std::array<std::int64_t, 3> g;
    std::int64_t rank, comp;
  };
  std::vector<Side> sides;
  for (int r = 0; r < size; ++r)
    for (int i = recv_off[r]; i < recv_off[r] + recv_n[r]; i += 4)
      sides.push_back({{recv[i], recv[i + 1], recv[i + 2]}, r, recv[i + 3]});
  std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) { return a.g < b.g; });
  std::vector<std::int64_t> pairs;
  std::int64_t unpaired = 0;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j].g == sides[i].g) ++j;
    if (j - i == 2)
      pairs.insert(pairs.end(),
                   {sides[i].rank, sides[i].comp, sides[i + 1].rank, sides[i + 1].comp});
    else
      ++unpaired;
    i = j;
  }
  std::int64_t any_unpaired = 0;
  MPI_Allreduce(&unpaired, &any_unpaired, 1, MPI_INT64_T, MPI_SUM, comm);
  if (any_unpaired)
    throw Error("distributed regions: " + std::to_string(any_unpaired) +
                " rank border faces have no tet on the other side (a bug)");

  // Rank 0 joins the components and orders them by decreasing volume (ties: first tet).
  const std::vector<double> volumes = gatherv(comm, volume, 0);
  const std::vector<std::int64_t> all_pairs = gatherv(comm, pairs, 0);
  const int ncomp = static_cast<int>(volume.size());
  std::vector<int> comps(static_cast<std::size_t>(size)),
      comp_off(static_cast<std::size_t>(size), 0);
  MPI_Gather(&ncomp, 1, MPI_INT, comps.data(), 1, MPI_INT, 0, comm);
  std::vector<int> region_of;  // per global component, on rank 0
  std::int64_t regions = 0;
  if (rank == 0) {
    for (int r = 1; r < size; ++r) comp_off[r] = comp_off[r - 1] + comps[r - 1];
    const std::size_t total = volumes.size();
    std::vector<std::uint32_t> cp(total);
    std::iota(cp.begin(), cp.end(), 0u);
    for (std::size_t i = 0; i < all_pairs.size(); i += 4)
      join(cp, static_cast<std::uint32_t>(comp_off[all_pairs[i]] + all_pairs[i + 1]),
           static_cast<std::uint32_t>(comp_off[all_pairs[i + 2]] + all_pairs[i + 3]));
    std::vector<double> vol(total, 0.0);
    for (std::uint32_t c = 0; c < total; ++c) vol[find(cp, c)] += volumes[c];
    std::vector<std::uint32_t> roots;
    for (std::uint32_t c = 0; c < total; ++c)
      if (find(cp, c) == c) roots.push_back(c);
    std::stable_sort(roots.begin(), roots.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return vol[a] > vol[b]; });
    std::vector<int> id(total, -1);
    for (std::size_t k = 0; k < roots.size(); ++k) id[roots[k]] = static_cast<int>(k);
    region_of.resize(total);
    for (std::uint32_t c = 0; c < total; ++c) region_of[c] = id[find(cp, c)];
    regions = static_cast<std::int64_t>(roots.size());
  }
  std::vector<int> mine(static_cast<std::size_t>(ncomp));
  MPI_Scatterv(region_of.data(), comps.data(), comp_off.data(), MPI_INT, mine.data(), ncomp,
               MPI_INT, 0, comm);
  MPI_Bcast(&regions, 1, MPI_INT64_T, 0, comm);
  m.cell_region.resize(n);
  for (std::uint32_t t = 0; t < n; ++t) m.cell_region[t] = mine[comp_of[find(parent, t)]];
  return static_cast<std::size_t>(regions);
}

std::size_t tag_rank_mesh(MPI_Comm comm, RankMesh& rm, const mesh::TriangleSurface& s,
                          const mesh::SurfaceIndex& index) {
  mesh::tag_boundary(rm.mesh, s, index);
  return label_regions(comm, rm);
}

mesh::TetMesh gather_mesh(MPI_Comm comm, const RankMesh& rm, int root) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rm.global_vertices >= (std::int64_t{1} << 32))
    throw LimitError("gathering " + std::to_string(rm.global_vertices) +
                     " vertices on one rank exceeds 32-bit vertex ids");
  const mesh::TetMesh& m = rm.mesh;
  std::vector<std::int64_t> ids, cells, facets;
  std::vector<double> coords;
  std::vector<int> regions(m.cell_region), markers(m.boundary_marker);
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (rm.owned[v]) {
      ids.push_back(rm.global_id[v]);
      coords.insert(coords.end(), m.vertices[v].begin(), m.vertices[v].end());
    }
  for (const auto& c : m.cells)
    for (auto v : c) cells.push_back(rm.global_id[v]);
  for (const auto& b : m.boundary)
    for (auto v : b) facets.push_back(rm.global_id[v]);
  const auto all_ids = gatherv(comm, ids, root);
  const auto all_coords = gatherv(comm, coords, root);
  const auto all_cells = gatherv(comm, cells, root);
  const auto all_regions = gatherv(comm, regions, root);
  const auto all_facets = gatherv(comm, facets, root);
  const auto all_markers = gatherv(comm, markers, root);
  mesh::TetMesh out;
  if (rank != root) return out;
  out.vertices.resize(static_cast<std::size_t>(rm.global_vertices));
  for (std::size_t i = 0; i < all_ids.size(); ++i)
    out.vertices[static_cast<std::size_t>(all_ids[i])] = {all_coords[3 * i], all_coords[3 * i + 1],
                                                          all_coords[3 * i + 2]};
  for (std::size_t i = 0; i < all_cells.size(); i += 4)
    out.cells.push_back({static_cast<std::uint32_t>(all_cells[i]),
                         static_cast<std::uint32_t>(all_cells[i + 1]),
                         static_cast<std::uint32_t>(all_cells[i + 2]),
                         static_cast<std::uint32_t>(all_cells[i + 3])});
  out.cell_region = all_regions;
  for (std::size_t i = 0; i < all_facets.size(); i += 3)
    out.boundary.push_back({static_cast<std::uint32_t>(all_facets[i]),
                            static_cast<std::uint32_t>(all_facets[i + 1]),
                            static_cast<std::uint32_t>(all_facets[i + 2])});
  out.boundary_marker = all_markers;
  out.region_names = m.region_names;
  out.marker_names = m.marker_names;
  return out;
}

}  // namespace treemesh::distributed
