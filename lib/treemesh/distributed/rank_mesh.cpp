// A rank's part of the distributed mesh (rank_mesh.h).
#include "treemesh/distributed/rank_mesh.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>

#include "treemesh/core/error.h"
#include "treemesh/distributed/collective.h"
#include "treemesh/distributed/halo.h"
#include "treemesh/distributed/local_lattice.h"
#include "treemesh/distributed/warp_certificate.h"
#include "treemesh/geometry/tet_boundary.h"

namespace treemesh::distributed {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Every vertex of an own tet is solid: complete, and each tet around it (all exact) has
/// certified vertices.
bool own_tets_solid(const LocalLattice& ll, const std::vector<char>& cert) {
  const auto& lat = ll.lattice;
  std::vector<char> solid(ll.vertex_complete.begin(), ll.vertex_complete.end());
  for (std::size_t k = 0; k < lat.tets.size(); ++k) {
    const auto& t = lat.tets[k];
    const bool good = cert[t[0]] && cert[t[1]] && cert[t[2]] && cert[t[3]];
    if (!good)
      for (auto v : t) solid[v] = 0;
  }
  for (std::size_t k = 0; k < lat.tets.size(); ++k)
    if (ll.tet_layer[k] == 0)
      for (auto v : lat.tets[k])
        if (!solid[v]) return false;
  return true;
}

struct CoordKey {
  std::uint64_t b[3];
  bool operator==(const CoordKey&) const = default;
};
struct CoordHash {
  std::size_t operator()(const CoordKey& k) const {
    return std::hash<std::uint64_t>()(k.b[0] * 0x9E3779B97F4A7C15ull ^
                                      k.b[1] * 0xC2B2AE3D27D4EB4Full ^ k.b[2]);
  }
};
CoordKey key_of(const Vec<3>& p) {
  return {std::bit_cast<std::uint64_t>(p[0]), std::bit_cast<std::uint64_t>(p[1]),
          std::bit_cast<std::uint64_t>(p[2])};
}

/// Global ids: owners number theirs, the others ask the owner by coordinates.
void number_vertices(MPI_Comm comm, const std::vector<int>& owner, RankMesh& rm) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const auto& pts = rm.mesh.vertices;
  std::int64_t owned = 0;
  for (std::size_t v = 0; v < pts.size(); ++v) owned += owner[v] == rank;
  std::int64_t offset = 0;
  MPI_Exscan(&owned, &offset, 1, MPI_INT64_T, MPI_SUM, comm);
  if (rank == 0) offset = 0;
  MPI_Allreduce(&owned, &rm.global_vertices, 1, MPI_INT64_T, MPI_SUM, comm);
  rm.global_id.assign(pts.size(), -1);
  rm.owned.assign(pts.size(), 0);
  std::unordered_map<CoordKey, std::int64_t, CoordHash> mine;
  std::int64_t next = offset;
  for (std::size_t v = 0; v < pts.size(); ++v)
    if (owner[v] == rank) {
      rm.global_id[v] = next;
      rm.owned[v] = 1;
      mine.emplace(key_of(pts[v]), next++);
    }
  // Requests: coordinates of the vertices others own, grouped by owner.
  std::vector<std::vector<std::size_t>> asked(static_cast<std::size_t>(size));
  for (std::size_t v = 0; v < pts.size(); ++v)
    if (owner[v] != rank) asked[static_cast<std::size_t>(owner[v])].push_back(v);
  std::vector<int> send_n(size), recv_n(size), send_off(size), recv_off(size);
  for (int r = 0; r < size; ++r) send_n[r] = static_cast<int>(3 * asked[r].size());
  MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm);
  int ns = 0, nr = 0;
  for (int r = 0; r < size; ++r)
    send_off[r] = ns, ns += send_n[r], recv_off[r] = nr, nr += recv_n[r];
  std::vector<double> send(static_cast<std::size_t>(ns)), recv(static_cast<std::size_t>(nr));
  for (int r = 0; r < size; ++r)
    for (std::size_t i = 0; i < asked[r].size(); ++i)
      for (int a = 0; a < 3; ++a) send[send_off[r] + 3 * i + a] = pts[asked[r][i]][a];
  MPI_Alltoallv(send.data(), send_n.data(), send_off.data(), MPI_DOUBLE, recv.data(), recv_n.data(),
                recv_off.data(), MPI_DOUBLE, comm);
  // Answers: one id per requested point (-1: not owned here, a bug reported below).
  std::vector<std::int64_t> answer(static_cast<std::size_t>(nr / 3));
  for (std::size_t i = 0; i < answer.size(); ++i) {
    const auto it = mine.find(key_of({recv[3 * i], recv[3 * i + 1], recv[3 * i + 2]}));
    answer[i] = it == mine.end() ? -1 : it->second;
  }
  std::vector<std::int64_t> got(static_cast<std::size_t>(ns / 3));
  for (int r = 0; r < size; ++r) send_n[r] /= 3, send_off[r] /= 3, recv_n[r] /= 3, recv_off[r] /= 3;
  MPI_Alltoallv(answer.data(), recv_n.data(), recv_off.data(), MPI_INT64_T, got.data(),
                send_n.data(), send_off.data(), MPI_INT64_T, comm);
  int missing = 0;
  for (int r = 0; r < size; ++r)
    for (std::size_t i = 0; i < asked[r].size(); ++i) {
      rm.global_id[asked[r][i]] = got[send_off[r] + i];
      missing += got[send_off[r] + i] < 0;
    }
  int any = 0;
  MPI_Allreduce(&missing, &any, 1, MPI_INT, MPI_MAX, comm);
  if (any) throw Error("distributed numbering: a border vertex is unknown to its owner (a bug)");
}

}  // namespace

RankMesh mesh_rank(const BandForest& f, const mesh::SurfaceIndex& index,
                   const RankMeshParams& params) {
  RankMesh rm;
  const auto t0 = std::chrono::steady_clock::now();
  LocalLattice ll;
  for (int layers = params.first_layers;; ++layers) {
    auto tk = std::chrono::steady_clock::now();
    const auto halo = build_halo(f, layers);
    rm.halo_s += seconds_since(tk);
    tk = std::chrono::steady_clock::now();
    // The last tries take the whole halo (if the band-only deep layers were the reason).
    const int full = layers + 2 >= params.max_layers ? layers : params.full_layers;
    collectively(f.comm(), [&] { ll = build_local_lattice(f, halo, full); });
    rm.piece_s += seconds_since(tk);
    tk = std::chrono::steady_clock::now();
    const auto& preset = params.stuffing.preset;
    const double alpha_max = std::max(preset.alpha_long, preset.alpha_short);
    const int ok = own_tets_solid(ll, certified_vertices(ll, index, alpha_max)) ? 1 : 0;
    rm.certify_s += seconds_since(tk);
    ++rm.tries;
    int all = 0;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, f.comm());
    if (all) {
      rm.halo_layers = layers;
      break;
    }
    if (layers >= params.max_layers)
      throw Error("the distributed mesher could not certify warping within a halo of " +
                  std::to_string(layers) +
                  " layers of leaves (warping chains cross the rank "
                  "borders further; a limit of this version)");
  }
  rm.lattice_vertices = ll.lattice.vertices.size();
  rm.lattice_tets = ll.lattice.tets.size();
  rm.lattice_s = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const auto& p = f.params();
  const double unit = 0.5 * std::ldexp(p.side, -p.depth);
  stuffing::Field field;
  field.value = [&](const Vec<3>& x) { return double(index.side(x)); };
  field.cut = [&](const Vec<3>& in, const Vec<3>& out) { return index.first_crossing(in, out); };
  std::vector<std::uint32_t> source;
  mesh::TetMesh all;
  collectively(f.comm(), [&] {
    all = stuffing::stuff(ll.lattice, p.origin, unit, field, params.stuffing, nullptr, &source);
  });
  ll.lattice = {};
  rm.stuffing_s = seconds_since(t1);

  const auto t2 = std::chrono::steady_clock::now();
  int rank = 0;
  MPI_Comm_rank(f.comm(), &rank);
  // Owners: the lowest rank among the leaves of the stuffed cells around each vertex.
  std::vector<int> owner_all(all.vertices.size(), INT_MAX);
  for (std::size_t c = 0; c < all.cells.size(); ++c) {
    const int r = ll.tet_rank[source[c]];
    for (auto v : all.cells[c]) owner_all[v] = std::min(owner_all[v], r);
  }
  std::vector<std::uint32_t> local(all.vertices.size(), 0xffffffffu);
  std::vector<int> owner;
  for (std::size_t c = 0; c < all.cells.size(); ++c) {
    if (ll.tet_layer[source[c]] != 0) continue;
    std::array<std::uint32_t, 4> cell;
    for (int i = 0; i < 4; ++i) {
      std::uint32_t& id = local[all.cells[c][i]];
      if (id == 0xffffffffu) {
        id = static_cast<std::uint32_t>(rm.mesh.vertices.size());
        rm.mesh.vertices.push_back(all.vertices[all.cells[c][i]]);
        owner.push_back(owner_all[all.cells[c][i]]);
      }
      cell[i] = id;
    }
    rm.mesh.cells.push_back(cell);
    rm.mesh.cell_region.push_back(0);
  }
  // Boundary facets: the piece's boundary faces that are faces of own cells (every vertex of an
  // own cell is solid, so the cells around it are all in the piece: a face of one piece cell
  // there is a face of one cell of the whole mesh). Outward, in the piece's order.
  {
    using Face = std::array<std::uint32_t, 3>;
    const auto sorted = [](Face f) {
      std::sort(f.begin(), f.end());
      return f;
    };
    // Only the faces whose three vertices are on the piece's boundary can be boundary faces.
    std::vector<char> on_boundary(all.vertices.size(), 0);
    for (const auto& b : all.boundary)
      for (auto v : b) on_boundary[v] = 1;
    std::vector<Face> own_faces;
    for (std::size_t c = 0; c < all.cells.size(); ++c)
      if (ll.tet_layer[source[c]] == 0)
        for (int k = 0; k < 4; ++k) {
          const Face f = mesh::tet_face(all.cells[c], k);
          if (on_boundary[f[0]] && on_boundary[f[1]] && on_boundary[f[2]])
            own_faces.push_back(sorted(f));
        }
    std::sort(own_faces.begin(), own_faces.end());
    for (const auto& b : all.boundary)
      if (std::binary_search(own_faces.begin(), own_faces.end(), sorted(b))) {
        rm.mesh.boundary.push_back({local[b[0]], local[b[1]], local[b[2]]});
        rm.mesh.boundary_marker.push_back(0);
      }
  }
  number_vertices(f.comm(), owner, rm);
  const std::int64_t cells = static_cast<std::int64_t>(rm.mesh.cells.size());
  MPI_Allreduce(&cells, &rm.global_cells, 1, MPI_INT64_T, MPI_SUM, f.comm());
  rm.numbering_s = seconds_since(t2);
  return rm;
}

}  // namespace treemesh::distributed
