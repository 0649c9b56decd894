// SurfaceIndex: its own linear test of an oriented manifold soup decides as CGAL's
// is_polygon_soup_a_polygon_mesh does (random defects on closed solids).
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "support/boxes.h"
#include "support/solids.h"
#include "treemesh/core/error.h"
#include "treemesh/surface/surface_index.h"

namespace {

using namespace treemesh;
using namespace treemesh::mesh;

bool cgal_says_polygon_mesh(const TriangleSurface& s) {
  std::vector<std::vector<std::size_t>> polys;
  for (const auto& t : s.triangles) polys.push_back({t[0], t[1], t[2]});
  return CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polys);
}

bool index_accepts(const TriangleSurface& s) {
  try {
    const SurfaceIndex index(s);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

TEST(SurfaceIndex, accepts_exactly_the_soups_cgal_calls_polygon_meshes) {
  std::mt19937 rng(3);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Two boxes (apart, or sharing a corner point: two fans at one vertex), or a cylinder.
    TriangleSurface s = trial % 3 == 0 ? treemesh::testing::faceted_cylinder(5 + trial % 7)
                                       : treemesh::testing::box_surface({0, 0, 0}, {1, 1, 1});
    if (trial % 3 != 0) {
      const TriangleSurface b = treemesh::testing::box_surface({1, 1, 1}, {2, 2, 2});
      const auto off = static_cast<std::uint32_t>(s.vertices.size());
      s.vertices.insert(s.vertices.end(), b.vertices.begin(), b.vertices.end());
      for (auto t : b.triangles) s.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
      if (trial % 3 == 2) {
        // Weld the second box's corner (1, 1, 1) onto the first's: a pinched vertex.
        std::uint32_t from = 0, to = 0;
        for (std::uint32_t v = 0; v < off; ++v)
          if (s.vertices[v] == Vec<3>{1, 1, 1}) to = v;
        for (std::uint32_t v = off; v < s.vertices.size(); ++v)
          if (s.vertices[v] == Vec<3>{1, 1, 1}) from = v;
        for (auto& t : s.triangles)
          for (auto& v : t)
            if (v == from) v = to;
      }
    }
    std::uniform_int_distribution<std::size_t> tri(0, s.triangles.size() - 1);
    switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
      case 0:
        break;  // as built
      case 1:
        std::swap(s.triangles[tri(rng)][1], s.triangles[tri(rng)][2]);
        break;  // flipped
      case 2:
        s.triangles.push_back(s.triangles[tri(rng)]);
        break;  // doubled
      case 3:
        s.triangles.erase(s.triangles.begin() + tri(rng));
        break;   // a hole
      case 4: {  // a repeated vertex in one triangle
        auto& t = s.triangles[tri(rng)];
        t[2] = t[0];
        break;
      }
    }
    const bool want = cgal_says_polygon_mesh(s);
    EXPECT_EQ(index_accepts(s), want) << "trial " << trial;
    (want ? accepted : refused) += 1;
  }
  EXPECT_GT(accepted, 50);
  EXPECT_GT(refused, 50);
}

}  // namespace
