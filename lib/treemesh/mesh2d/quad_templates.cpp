// de Berg's quadtree templates (see quad_templates.h).
#include "treemesh/mesh2d/quad_templates.h"

#include "treemesh/tree/neighbour.h"

namespace treemesh::mesh {

void template_triangles(int mask, const Box<2>& b, std::vector<Triangle2>& out) {
  const Vec<2> c0 = b.lo, c1{b.hi[0], b.lo[1]}, c2 = b.hi, c3{b.lo[0], b.hi[1]};
  if (mask == 0) {
    out.push_back({c0, c1, c2});
    out.push_back({c0, c2, c3});
    return;
  }
  const Vec<2> centre{0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1])};
  const Vec<2> mid[4] = {{centre[0], b.lo[1]}, {b.hi[0], centre[1]}, {centre[0], b.hi[1]},
                         {b.lo[0], centre[1]}};
  const Vec<2> corner[4] = {c0, c1, c2, c3};
  // Boundary counter-clockwise: corner i, then the midpoint of side i (between corners i, i+1).
  std::vector<Vec<2>> ring;
  for (int i = 0; i < 4; ++i) {
    ring.push_back(corner[i]);
    if (mask & (1 << i)) ring.push_back(mid[i]);
  }
  for (std::size_t i = 0; i < ring.size(); ++i)
    out.push_back({centre, ring[i], ring[(i + 1) % ring.size()]});
}

int midpoint_mask(const tree::Quadtree& t, tree::NodeId n) {
  // Side i faces: 0 -> -y, 1 -> +x, 2 -> +y, 3 -> -x.
  static constexpr int kAxis[4] = {1, 0, 1, 0};
  static constexpr int kSign[4] = {-1, +1, +1, -1};
  int mask = 0;
  for (int i = 0; i < 4; ++i) {
    const auto mu = tree::face_neighbour<2>(t, n, kAxis[i], kSign[i]);
    if (mu && !t.is_leaf(*mu) && t.node(*mu).level == t.node(n).level) mask |= 1 << i;
  }
  return mask;
}

}  // namespace treemesh::mesh
