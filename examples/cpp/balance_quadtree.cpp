// Balance a quadtree from points: the lecture's point quadtree of a clustered point set, 2:1
// balanced for face contacts, checked by the library's validators, one leaf's neighbours
// walked, the leaves written for ParaView. Exit 0 when the tree is valid and balanced.
//   balance_quadtree [OUT.vtu]
#include <treemesh/io/vtu_tree_writer.h>
#include <treemesh/tree/balance.h>
#include <treemesh/tree/neighbour.h>
#include <treemesh/tree/orthtree.h>
#include <treemesh/tree/validate.h>

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  namespace tree = treemesh::tree;
  // 200 points on a spiral that winds into (0.5, 0.5): dense in the middle, sparse outside.
  std::vector<treemesh::Vec<2>> points;
  for (int i = 0; i < 200; ++i) {
    const double r = 0.45 * std::pow(0.98, i), a = 0.4 * i;
    points.push_back({0.5 + r * std::cos(a), 0.5 + r * std::sin(a)});
  }
  auto t = tree::Quadtree::build(points, {.capacity = 1, .max_depth = 32});
  const std::size_t before = t.leaf_count();
  const tree::BalanceStats st = tree::balance(t, {.kind = tree::BalanceKind::face});
  const tree::Validation valid = tree::is_valid(t);
  const tree::Validation balanced = tree::is_balanced(t, tree::BalanceKind::face);
  std::printf("%zu points: %zu leaves, %zu after balancing (%zu splits), depth %d\n", points.size(),
              before, t.leaf_count(), st.splits, t.depth());
  // The north neighbour (the lecture's NordNachbar) of the leaf holding the first point.
  const tree::NodeId leaf = t.leaf_of(0);
  if (auto north = tree::face_neighbour(t, leaf, 1, +1))
    std::printf("leaf %u (level %d): north neighbour %u (level %d)\n", leaf, t.node(leaf).level,
                *north, t.node(*north).level);
  if (argc > 1) treemesh::io::write_tree_vtu(t, argv[1], treemesh::io::points_path_for(argv[1]));
  std::printf("is_valid %s, is_balanced %s\n", valid.ok ? "ok" : valid.message.c_str(),
              balanced.ok ? "ok" : balanced.message.c_str());
  return valid.ok && balanced.ok && st.splits > 0 ? 0 : 1;
}
