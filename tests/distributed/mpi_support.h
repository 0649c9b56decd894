#pragma once
// What the MPI tests share: the inputs, the serial reference tree, collectives on counts.

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "support/paths.h"
#include "support/solids.h"
#include "treemesh/distributed/band_forest.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/band_refine.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_index.h"
#include "treemesh/tree/balance.h"

namespace treemesh::testing {

/// A closed shell: the faceted cylinder (radius 1, height 2) with a smaller one inside, turned
/// inward (radius 0.85, z in [0.15, 1.85]): walls about two finest cells thick at the default
/// size, so the meshed region touches every rank border.
inline mesh::TriangleSurface cylinder_shell(int n) {
  mesh::TriangleSurface s = faceted_cylinder(n);
  const mesh::TriangleSurface inner = faceted_cylinder(n);
  const auto offset = static_cast<std::uint32_t>(s.vertices.size());
  for (const auto& p : inner.vertices)
    s.vertices.push_back({0.85 * p[0], 0.85 * p[1], 0.15 + 0.85 * p[2]});
  for (const auto& t : inner.triangles)
    s.triangles.push_back({t[0] + offset, t[2] + offset, t[1] + offset});
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

/// Two solids with named boundary groups: the faceted cylinder with its caps tagged (side 0,
/// bottom 1, top 2) and a smaller one beside it (radius 0.5, z in [0.5, 1.5], centre x = 2.4;
/// tag 3): two regions, four markers, names "side", "bottom", "top", "small".
inline mesh::TriangleSurface two_solids_with_groups(int n) {
  mesh::TriangleSurface s = faceted_cylinder(n);
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    s.triangle_tag[t] = t % 4 < 2 ? 1 + t % 4 : 0;
  const mesh::TriangleSurface small = faceted_cylinder(n);
  const auto offset = static_cast<std::uint32_t>(s.vertices.size());
  for (const auto& p : small.vertices)
    s.vertices.push_back({2.4 + 0.5 * p[0], 0.5 * p[1], 0.5 + 0.5 * p[2]});
  for (const auto& t : small.triangles) {
    s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    s.triangle_tag.push_back(3);
  }
  s.tag_names = {"side", "bottom", "top", "small"};
  return s;
}

/// The test inputs: the torus of meshes/, a faceted cylinder, a thin cylinder shell and two
/// solids with named groups, built in code.
inline mesh::TriangleSurface mpi_input(const std::string& name) {
  if (name == "torus") return io::read_surface(std::string(source_dir()) + "/meshes/torus.off");
  if (name == "shell") return cylinder_shell(12);
  if (name == "groups") return two_solids_with_groups(12);
  return faceted_cylinder(12);
}

/// The serial mesher's band parameters at finest side bound h (0: the default, extent / 32).
inline mesh::BandRefineParams band_params(const mesh::SurfaceIndex& index, double h = 0) {
  const Box<3> bb = index.bbox();
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, bb.hi[a] - bb.lo[a]);
  const mesh::BandRoot root = mesh::band_root(bb, h > 0 ? h : extent / mesh::kDefaultCellsAcross);
  mesh::BandRefineParams p;
  p.origin = root.origin;
  p.side = root.side;
  p.depth = root.depth;
  return p;
}

/// The serial tree (refine_band + face+edge balance) as p4est leaf keys in for_each_leaf order.
inline std::vector<distributed::LeafKey> serial_leaves(const mesh::SurfaceIndex& index,
                                                       const mesh::BandRefineParams& p) {
  auto t = mesh::refine_band(index, p);
  tree::balance(t, {.kind = tree::BalanceKind::face_edge});
  std::vector<distributed::LeafKey> out;
  t.for_each_leaf([&](tree::NodeId n) {
    const auto& nd = t.node(n);
    const int shift = 19 - nd.level;
    out.push_back({static_cast<std::int32_t>(nd.coord[0] << shift),
                   static_cast<std::int32_t>(nd.coord[1] << shift),
                   static_cast<std::int32_t>(nd.coord[2] << shift), nd.level});
  });
  return out;
}

inline int mpi_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int mpi_size() {
  int s = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}
/// Every rank's value, on every rank.
inline std::vector<std::int64_t> all_gather(std::int64_t v) {
  std::vector<std::int64_t> out(static_cast<std::size_t>(mpi_size()));
  MPI_Allgather(&v, 1, MPI_INT64_T, out.data(), 1, MPI_INT64_T, MPI_COMM_WORLD);
  return out;
}

}  // namespace treemesh::testing
